%SDRE_GAIN  SDRE gain of the hydraulic actuator model (MEX gateway over the C core).
%   K = SDRE_GAIN(X, Q, R) is the state-dependent Riccati gain at each state, u = -K' (x - x_d),
%   with Q = diag(0, Q, 0, 0, 0) and R = R (Q >= 0, R > 0).
%   X is 5 x N, one state [ydot (m/s); y (m); P_L (Pa); vedot (V/s); ve (V)] per column, or
%   one state as a 1 x 5 row; K has the size of X: column j is the gain
%   [K_ydot (V s/m); K_y (V/m); K_PL (V/Pa); K_vedot (s); K_ve (-)] at column j. K_y is
%   always sqrt(Q/R).
%
%   [K, STATUS] = SDRE_GAIN(X, Q, R, PARAMS, METHOD) also returns the 1 x N cellstr of
%   statuses ('ok', 'not_stabilizable' in the dead band or at |P_L| >= Ps, 'no_convergence',
%   'invalid_input' for a non-finite state). Columns without 'ok' are NaN in K; without
%   the STATUS output they raise the warning 'sdre:notOk'.
%   PARAMS is a struct of model parameters (m sigma Fc mu N Ap V0 beta kqp kqn vep ven ve0
%   ke wn zeta Ps dve; the others keep the identified rig's values) or [].
%   METHOD is 'structured' (default) or 'generic'.
%
%   Every column is computed from a cold start, exactly as sdre-gain computes each row.
%
%   Errors: sdre:invalidInput, sdre:unknownParameter, sdre:nargin, sdre:nargout.
%
%   Example (the README's gain):
%      K = sdre_gain([0.1; 0.01; 1e6; 0; 2], 1e6, 1)
%
%   See also SDRE_SIL. Documentation: docs/octave.md.
function varargout = sdre_gain(varargin) %#ok<STOUT,INUSD>
  error('sdre:notBuilt', 'sdre_gain.mex is missing: build the CMake target sdre_octave');
end
