% sdre_gain at the state of the README and of the design notes, x = (0.1, 0.01, 1e6, 0, 2),
% q = 1e6, r = 1, against the 60-digit reference of tools/reference/gen_reference.py (its row
% 'typical gain of the design notes': P = U21 U11^-1 from the stable eigenvectors of H at 60
% digits, inputs taken as the exact doubles, printed as the nearest doubles).
x = [0.1; 0.01; 1e6; 0; 2];
reference = [-0.2437518547830551; 1000.0; 1.9306873066920727e-07; 0.004413122055265235; ...
             1.0516429841268502];

K = sdre_gain(x, 1e6, 1);
assert(isequal(size(K), [5 1]), 'K is %dx%d, expected 5x1', size(K, 1), size(K, 2));
relative = abs(K - reference) ./ abs(reference);
fprintf('structured: max relative error %.3g against the 60-digit reference\n', max(relative));
assert(all(relative <= 1e-12), 'K(%d) = %.17g, reference %.17g', ...
       find(relative > 1e-12, 1), K(find(relative > 1e-12, 1)), ...
       reference(find(relative > 1e-12, 1)));
% The position entry is sqrt(q/r) (the plant's integrator), the route's own post-check is 1e-6.
assert(abs(K(2) - sqrt(1e6 / 1)) <= 1e-12 * 1000, 'K_y = %.17g, expected 1000', K(2));

% The generic route (dense Hamiltonian eigenvalues + pole placement), same reference.
[Kg, status] = sdre_gain(x, 1e6, 1, [], 'generic');
assert(isequal(status, {'ok'}));
relative = abs(Kg - reference) ./ abs(reference);
fprintf('generic: max relative error %.3g\n', max(relative));
assert(all(relative <= 1e-10), 'generic route: relative error %.3g', max(relative));

% A 1 x 5 row gives a 1 x 5 row; the status output does not change K.
[K2, status] = sdre_gain(x, 1e6, 1);
assert(isequal(status, {'ok'}), 'status %s', status{1});
assert(isequal(K2, K));
assert(isequal(sdre_gain(x', 1e6, 1), K'));

% Printed with Octave's default format, the gain reads as the README prints it.
printed = sscanf(evalc('disp(sdre_gain([0.1;0.01;1e6;0;2], 1e6, 1))'), '%f');
readme = [-0.24375; 1000; 1.9307e-07; 0.0044131; 1.0516];
assert(isequal(printed, readme), 'disp printed %s', mat2str(printed', 5));
disp('octave.gain_readme: ok');
