% Every error of sdre_sil raises its identifier (never a crash). Needs SDRE_TEST_WORK.
work = getenv('SDRE_TEST_WORK');
assert(~isempty(work), 'set SDRE_TEST_WORK');
if ~exist(work, 'dir')
  mkdir(work);
end
short = 'sdre_sil(struct(''duration'', 1.5, ''quiet'', true';  % a quick run, options appended

expect_error('sdre:nargin', 'sdre_sil(struct(), 1);');
expect_error('sdre:nargout', '[a, b, c, d, e] = sdre_sil(struct(''quiet'', true));');

% options itself
expect_error('sdre:invalidInput', 'sdre_sil(5);');
expect_error('sdre:invalidInput', 'sdre_sil(''--quiet'');');
expect_error('sdre:invalidInput', 'sdre_sil({''quiet'', true});');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''quiet'', {true, true}));');

% names
expect_error('sdre:unknownOption', 'sdre_sil(struct(''frobnicate'', 1));');
expect_error('sdre:unknownOption', 'sdre_sil(struct(''position_filter'', 80));');
expect_error('sdre:unknownOption', 'sdre_sil(struct(''Q'', 1e6));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''help'', true));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''version'', true));');

% values the options refuse (the messages of sdre-sil)
expect_error('sdre:invalidOption', 'sdre_sil(struct(''r'', 0));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''q'', -1));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''position_filter_hz'', 500));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''position_filter_hz'', ''fast''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''scenario'', ''square''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''controller'', ''pid''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''noise'', ''maybe''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''plant_flow'', ''laminar''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''substeps'', 2.5));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''substeps'', 0));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''seed'', -1));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''deadband_compensation'', 2));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''fault'', ''position:boom:1''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''estop'', ''2:x''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''model_param'', ''m=abc''));');
% ... and the ones the run refuses
expect_error('sdre:invalidOption', 'sdre_sil(struct(''amplitude'', 0.5));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''duration'', 0.5));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''plant_param'', ''m=-5''));');
expect_error('sdre:invalidOption', 'sdre_sil(struct(''model_param'', struct(''dve'', 0)));');
expect_error('sdre:invalidOption', ...
             sprintf('sdre_sil(struct(''trajectory'', ''%s''));', fullfile(work, 'none.csv')));

% parameter names
expect_error('sdre:unknownParameter', 'sdre_sil(struct(''plant_param'', ''nope=1''));');
expect_error('sdre:unknownParameter', 'sdre_sil(struct(''model_param'', {{''m=450'', ''nope=1''}}));');
expect_error('sdre:unknownParameter', 'sdre_sil(struct(''plant_param'', struct(''nope'', 1)));');

% MATLAB values that are no option value
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', NaN));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', Inf));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', [1e6 1e6]));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', 1e6 + 1i));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', sparse(1e6)));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', {{''1e6''}}));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''q'', struct(''value'', 1e6)));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''amplitude'', true));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''quiet'', ''yes''));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''log'', [''a''; ''b'']));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''plant_param'', 5));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''plant_param'', struct(''m'', NaN)));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''plant_param'', struct(''m'', {441, 450})));');
expect_error('sdre:invalidInput', 'sdre_sil(struct(''fault'', {{5}}));');

% runs that fail
expect_error('sdre:nonFinite', [short ', ''plant_param'', ''beta=1e300''));']);
expect_error('sdre:setupFailed', ...
             [short sprintf(', ''log'', ''%s''));', fullfile(work, 'no_dir', 'log.csv'))]);
expect_error('sdre:setupFailed', ...
             [short sprintf(', ''metrics'', ''%s''));', fullfile(work, 'no_dir', 'm.json'))]);

% not errors: [] and struct() are the defaults; quiet = false prints the table
[t, y, u, info] = sdre_sil(struct('quiet', true, 'duration', 1.5));
assert(info.completed && numel(t) == 1500);
evalc('t = sdre_sil([]);');
assert(numel(t) == 5000, '[]: %d ticks, expected the paper scenario''s 5000', numel(t));
table = evalc('sdre_sil(struct(''quiet'', false, ''duration'', 1.5));');
assert(~isempty(strfind(table, 'max tracking error (m)')), 'no table printed');
assert(isempty(evalc('sdre_sil(struct(''quiet'', true, ''duration'', 1.5));')), 'quiet printed');
disp('octave.sil_errors: ok');
