% sdre_sil gives what sdre-sil gives on the same options: info has the keys and values of the
% --metrics JSON (to its 9 digits; the host timings only exist), the metrics file the gateway
% writes is the tool's line for line, and t, y, u are the log's time, true position and command.
% Needs SDRE_SIL_TOOL (the sdre-sil binary) and SDRE_TEST_WORK.
tool = getenv('SDRE_SIL_TOOL');
work = getenv('SDRE_TEST_WORK');
assert(~isempty(tool) && ~isempty(work), 'set SDRE_SIL_TOOL and SDRE_TEST_WORK');
if ~exist(work, 'dir')
  mkdir(work);
end
timing = {'wall_seconds', 'log_seconds', 'speed_up', 'speed_up_without_log'};

% "key": value pairs of the JSON object sdre-sil writes (one per line).
function [keys, values] = json_pairs(path)
  tokens = regexp(fileread(path), '"(\w+)": ("[^"]*"|\[[^\]]*\]|[^,\n]+)', 'tokens');
  keys = cellfun(@(t) t{1}, tokens, 'UniformOutput', false);
  values = cellfun(@(t) t{2}, tokens, 'UniformOutput', false);
  % The per-cycle results of a protocol run (lists of objects) are in the JSON file only; info
  % holds the flat metrics. These cases run no protocol, so the lists are empty.
  keep = ~ismember(keys, {'cycles', 'blocks'});
  keys = keys(keep);
  values = values(keep);
end

% A value of info as sdre-sil writes it in the JSON.
function text = as_json(v)
  if iscell(v)
    text = ['[' strjoin(cellfun(@(s) ['"' s '"'], v, 'UniformOutput', false), ', ') ']'];
  elseif ischar(v)
    text = ['"' v '"'];
  elseif islogical(v)
    text = ifelse_text(v, 'true', 'false');
  elseif isnan(v)
    text = 'null';
  else
    text = sprintf('%.9g', v);
  end
end

function text = ifelse_text(c, a, b)
  if c
    text = a;
  else
    text = b;
  end
end

function check_case(tool, work, name, args, options, timing)
  json = fullfile(work, [name '_tool.json']);
  log = fullfile(work, [name '_tool.csv']);
  json_mex = fullfile(work, [name '_mex.json']);
  rc = system(sprintf('"%s" %s --metrics "%s" --log "%s" --quiet', tool, args, json, log));
  assert(rc == 0, '%s: sdre-sil exited %d', name, rc);
  options.metrics = json_mex;
  options.quiet = true;
  [t, y, u, info] = sdre_sil(options);

  [keys, values] = json_pairs(json);
  assert(isequal(sort(keys), sort(fieldnames(info)')), '%s: info fields differ from the JSON', ...
         name);
  for k = 1:numel(keys)
    v = info.(keys{k});
    if any(strcmp(keys{k}, timing))
      assert(isnumeric(v) && v >= 0, '%s: info.%s', name, keys{k});
    else
      assert(strcmp(as_json(v), values{k}), '%s: info.%s = %s, sdre-sil wrote %s', name, ...
             keys{k}, as_json(v), values{k});
    end
  end
  % The gateway's own --metrics file: the same writer, the same lines but the timings.
  [keys_mex, values_mex] = json_pairs(json_mex);
  assert(isequal(keys_mex, keys), '%s: the gateway''s JSON has other keys', name);
  for k = 1:numel(keys)
    assert(any(strcmp(keys{k}, timing)) || strcmp(values_mex{k}, values{k}), ...
           '%s: %s is %s in the gateway''s JSON, %s in the tool''s', name, keys{k}, ...
           values_mex{k}, values{k});
  end

  % t, y, u against the log: time_s (microseconds), y_true_m and u_V (9 digits).
  f = fopen(log);
  header = strsplit(fgetl(f), ',');
  columns = textscan(f, [repmat('%f', 1, 25) '%s%s' repmat('%f', 1, 6)], 'Delimiter', ',');
  fclose(f);
  column = @(name) columns{strcmp(header, name)};
  n = info.ticks;
  assert(isequal(size(t), [n 1]) && isequal(size(y), [n 1]) && isequal(size(u), [n 1]), ...
         '%s: t, y, u are not %d x 1', name, n);
  assert(numel(column('time_s')) == n, '%s: the log has %d rows, info.ticks %d', name, ...
         numel(column('time_s')), n);
  assert(max(abs(t - column('time_s'))) <= 1e-9, '%s: t differs from the log', name);
  assert(all(abs(y - column('y_true_m')) <= 1e-8 * abs(y)), '%s: y is not y_true_m', name);
  assert(all(abs(u - column('u_V')) <= 1e-8 * abs(u)), '%s: u is not u_V', name);
  fprintf('%s: %d ticks, max error %.6g m, %d metrics as sdre-sil''s\n', name, n, ...
          info.max_abs_error_m, numel(keys) - numel(timing));
end

% The paper scenario: no options at all on the gateway's side.
check_case(tool, work, 'paper', '--scenario paper-sine', struct(), timing);

% Options of every kind: numbers, counts, words, on/off, texts, parameters as a struct and as
% a cell array, a repeated fault.
args = ['--amplitude 0.02 --frequency 2 --duration 3 --q 8e5 --r 2 --position-filter-hz 80 ' ...
        '--deadband-compensation 0.25 --plant-param vep=0.55 --plant-param beta=1.2e9 ' ...
        '--model-param m=450 --model-param zeta=0.65 --plant-flow symmetric --substeps 5 ' ...
        '--noise on --seed 7 --fault pressure_a:stuck:2 --fault spool:offset:2.5:2.6:0.01 ' ...
        '--estop 2.8:2.9'];
options = struct('amplitude', 0.02, 'frequency', '2', 'duration', 3, 'q', 8e5, 'r', 2, ...
                 'position_filter_hz', 80, 'deadband_compensation', 0.25, ...
                 'plant_param', struct('vep', 0.55, 'beta', 1.2e9), ...
                 'model_param', {{'m=450', 'zeta=0.65'}}, 'plant_flow', 'symmetric', ...
                 'substeps', 5, 'noise', true, 'seed', int32(7), ...
                 'fault', {{'pressure_a:stuck:2', 'spool:offset:2.5:2.6:0.01'}}, ...
                 'estop', '2.8:2.9');
check_case(tool, work, 'options', args, options, timing);

% The tracking mode on a sine beyond the valve: the controller word and a saturated count.
check_case(tool, work, 'tracking', '--controller tracking --amplitude 0.1 --frequency 3', ...
           struct('controller', 'tracking', 'amplitude', 0.1, 'frequency', 3), timing);
disp('octave.sil_metrics: ok');
