% sdre_gain on 5 x N batches equals sdre-gain on the same states, bit for bit: statuses, and
% every gain of an ok row (sdre-gain prints 17 significant digits, which parse back to the same
% double). sdre_gain warm-starts along the columns, so its batch equals `sdre-gain --warm-start`;
% against the cold-started `sdre-gain` the warm start changes last bits only (the gains agree to
% the golden bound). Needs SDRE_GAIN_TOOL (the sdre-gain binary) and SDRE_TEST_WORK.
tool = getenv('SDRE_GAIN_TOOL');
work = getenv('SDRE_TEST_WORK');
assert(~isempty(tool) && ~isempty(work), 'set SDRE_GAIN_TOOL and SDRE_TEST_WORK');
if ~exist(work, 'dir')
  mkdir(work);
end

% Deterministic states over the envelope (|ydot| <= 2.2 m/s, |y| <= 0.2 m, |P_L| <= 1.02 Ps,
% |vedot| <= 5000 V/s, |ve| <= 10 V): a Kronecker sequence, so about 3 % of the spool
% positions fall in the dead band and some pressures beyond supply (not_stabilizable rows).
function X = states(n)
  u = mod((1:n)' * [0.6180339887498949, 0.7548776662466927, 0.5698402909980532, ...
                    0.8191725133961645, 0.4142135623730950], 1)';
  X = [2.2; 0.2; 6.12e6; 5000; 10] .* (2 * u - 1);
end

% Writes X in sdre-gain's input format, runs it, returns its statuses and gains.
function [K, status] = sdre_gain_tool(tool, work, name, X, q, r, extra)
  csv = fullfile(work, [name '.csv']);
  out = fullfile(work, [name '.out']);
  f = fopen(csv, 'w');
  fprintf(f, 'ydot,y,PL,vedot,ve,q,r\n');
  fprintf(f, '%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n', ...
          [X; repmat([q; r], 1, size(X, 2))]);
  fclose(f);
  rc = system(sprintf('"%s" --input "%s" %s > "%s"', tool, csv, extra, out));
  assert(rc == 0, 'sdre-gain exited %d', rc);
  lines = strsplit(strtrim(fileread(out)), "\n");
  assert(numel(lines) == size(X, 2), 'sdre-gain printed %d lines for %d rows', ...
         numel(lines), size(X, 2));
  K = nan(5, numel(lines));
  status = cell(1, numel(lines));
  for j = 1:numel(lines)
    fields = strsplit(lines{j}, ',');
    status{j} = fields{1};
    if strcmp(status{j}, 'ok')
      K(:, j) = str2double(fields(2:6))';
    end
  end
end

function check_equal(K, status, Kcli, statuscli, what)
  assert(isequal(status, statuscli), '%s: status differs in column %d (%s, sdre-gain %s)', ...
         what, find(~strcmp(status, statuscli), 1), status{find(~strcmp(status, statuscli), 1)}, ...
         statuscli{find(~strcmp(status, statuscli), 1)});
  ok = strcmp(status, 'ok');
  assert(all(all(isnan(K(:, ~ok)))), '%s: K not NaN where the status is not ok', what);
  same = typecast(K(:, ok)(:), 'uint64') == typecast(Kcli(:, ok)(:), 'uint64');
  assert(all(same), '%s: %d of %d gain entries differ from sdre-gain', what, ...
         sum(~same), numel(same));
  fprintf('%s: %d columns, %d ok, every status and bit as sdre-gain\n', what, numel(status), ...
          sum(ok));
end

% 1000 states with the default model, q = 1e6, r = 1, the structured route; the last columns:
% the centred spool (dead band), P_L = Ps, a NaN entry (invalid_input).
X = states(1000);
X(:, 998) = [0.1; 0.01; 1e6; 0; 0];
X(:, 999) = [0.1; 0.01; 6e6; 0; 2];
X(:, 1000) = [0.1; NaN; 1e6; 0; 2];
[K, status] = sdre_gain(X, 1e6, 1);
[Kcli, statuscli] = sdre_gain_tool(tool, work, 'structured', X, 1e6, 1, '--warm-start');
assert(sum(strcmp(status, 'not_stabilizable')) >= 10 && strcmp(status{1000}, 'invalid_input'), ...
       'the batch misses its dead-band and invalid rows');
check_equal(K, status, Kcli, statuscli, 'structured, 5 x 1000');

% Other parameters, weights and the generic route.
params = struct('m', 450, 'beta', 1.2e9, 'zeta', 0.6, 'vep', 0.5);
X = states(300);
[K, status] = sdre_gain(X, 1e8, 0.01, params, 'generic');
[Kcli, statuscli] = sdre_gain_tool(tool, work, 'generic', X, 1e8, 0.01, ...
  '--warm-start --method generic --model-param m=450 --model-param beta=1.2e9 --model-param zeta=0.6 --model-param vep=0.5');
check_equal(K, status, Kcli, statuscli, 'generic, params, 5 x 300');
% Along a trajectory (a 0.04 m, 1 Hz sine sampled at 1 kHz, the paper's scenario) the warm start
% is what the controller does; it must differ from cold starts in some bits (else the columns
% were not warm-started) and agree with them to the golden bound e <= 1e-11, checked by
% sdre-check-gains (the project's metric e).
t = (0:999) / 1000;
w = 2 * pi;
X = [0.04 * w * cos(w * t); 0.04 * sin(w * t); 1e6 * sin(w * t + 0.3); ...
     500 * cos(w * t); 2 + 0.5 * sin(w * t)];
[K, status] = sdre_gain(X, 1e6, 1);
[Kwarm, statuswarm] = sdre_gain_tool(tool, work, 'trajectory_warm', X, 1e6, 1, '--warm-start');
check_equal(K, status, Kwarm, statuswarm, 'trajectory, 5 x 1000, warm');
[Kcold, statuscold] = sdre_gain_tool(tool, work, 'trajectory_cold', X, 1e6, 1, '');
assert(isequal(status, statuscold) && all(strcmp(status, 'ok')), 'trajectory: statuses');
differ = sum(typecast(K(:), 'uint64') ~= typecast(Kcold(:), 'uint64'));
fprintf('trajectory: warm vs cold, %d of %d entries differ\n', differ, numel(K));
assert(differ > 0, 'the columns were not warm-started (bit-identical to cold starts)');
mex_out = fullfile(work, 'trajectory_mex.out');
f = fopen(mex_out, 'w');
fprintf(f, 'ok,%.17g,%.17g,%.17g,%.17g,%.17g\n', K);
fclose(f);
check = getenv('SDRE_CHECK_TOOL');
assert(~isempty(check), 'set SDRE_CHECK_TOOL');
rc = system(sprintf('"%s" outputs "%s" "%s" 1e-11', check, ...
                    fullfile(work, 'trajectory_cold.out'), mex_out));
assert(rc == 0, 'warm vs cold outside e <= 1e-11 (sdre-check-gains exit %d)', rc);
% One column is a cold start: bit for bit the cold sdre-gain.
assert(isequal(typecast(sdre_gain(X(:, 500), 1e6, 1), 'uint64'), ...
               typecast(Kcold(:, 500), 'uint64')), 'a single column is not a cold start');
disp('octave.gain_batch: ok');
