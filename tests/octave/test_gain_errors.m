% Every error of sdre_gain raises its identifier (never a crash), and columns without a gain
% warn with sdre:notOk unless the status is asked for.
x = [0.1; 0.01; 1e6; 0; 2];

expect_error('sdre:nargin', 'sdre_gain();');
expect_error('sdre:nargin', 'sdre_gain(x, 1e6);');
expect_error('sdre:nargin', 'sdre_gain(x, 1e6, 1, [], ''structured'', 1);');
expect_error('sdre:nargout', '[a, b, c] = sdre_gain(x, 1e6, 1);');

% x: sizes, classes, complex, sparse
expect_error('sdre:invalidInput', 'sdre_gain(x(1:4), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain([x; 1], 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain([x x]'', 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(zeros(5, 2, 2), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain([], 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(''abcde'', 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(num2cell(x), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x + 1i, 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(sparse(x), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(single(x), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(int32(x), 1e6, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(true(5, 1), 1e6, 1);');

% q and r: scalars, finite, q >= 0, r > 0
expect_error('sdre:invalidInput', 'sdre_gain(x, NaN, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, Inf, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, -1, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, [1e6 1e6], 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, [], 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, ''1e6'', 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6 + 1i, 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, sparse(1e6), 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 0);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, -1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, NaN);');

% params: a scalar struct of known, finite, physically meaningful parameters
expect_error('sdre:unknownParameter', 'sdre_gain(x, 1e6, 1, struct(''nope'', 1));');
expect_error('sdre:unknownParameter', 'sdre_gain(x, 1e6, 1, struct(''M'', 441));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, struct(''m'', NaN));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, struct(''m'', [441 441]));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, struct(''m'', ''441''));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, struct(''m'', -5));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, struct(''m'', {441, 450}));');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, 5);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, {''m'', 441});');

% method
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, [], ''fast'');');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, [], 1);');
expect_error('sdre:invalidInput', 'sdre_gain(x, 1e6, 1, [], [''structured''; ''structured'']);');

% Not errors: a 5 x 0 batch, defaults given as [] or struct(), a parameter that is set.
[K, status] = sdre_gain(zeros(5, 0), 1e6, 1);
assert(isequal(size(K), [5 0]) && isequal(size(status), [1 0]));
assert(isequal(sdre_gain(x, 1e6, 1, struct()), sdre_gain(x, 1e6, 1)));
assert(isequal(sdre_gain(x, 1e6, 1, [], 'structured'), sdre_gain(x, 1e6, 1)));
assert(~isequal(sdre_gain(x, 1e6, 1, struct('m', 450)), sdre_gain(x, 1e6, 1)));

% States without a gain: NaN columns, statuses, and the warning only without [K, status].
X = [x, [0.1; 0.01; 1e6; 0; 0.2], [0.1; NaN; 1e6; 0; 2]];
lastwarn('');
[K, status] = sdre_gain(X, 1e6, 1);
[~, id] = lastwarn();
assert(isempty(id), 'warning %s although the status was asked for', id);
assert(isequal(status, {'ok', 'not_stabilizable', 'invalid_input'}), 'statuses %s', ...
       strjoin(status, ' '));
assert(all(isfinite(K(:, 1))) && all(isnan(K(:, 2))) && all(isnan(K(:, 3))));
K = sdre_gain(X, 1e6, 1);
[~, id] = lastwarn();
assert(strcmp(id, 'sdre:notOk'), 'warning ''%s'', expected sdre:notOk', id);
assert(isequal(isnan(K), isnan(sdre_gain(X, 1e6, 1, [], 'structured'))));
disp('octave.gain_errors: ok');
