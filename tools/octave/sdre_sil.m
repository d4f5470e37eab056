%SDRE_SIL  Software-in-the-loop run of the SDRE controller against the desktop plant.
%   [T, Y, U, INFO] = SDRE_SIL(OPTIONS) runs what sdre-sil runs with the same options and
%   returns, one row per 1 ms tick, the time T (s), the plant's true position Y (m, the
%   position the metrics' error uses, not the sensor reading) and the valve command U (V).
%   INFO holds the metrics, with the fields and values of sdre-sil's --metrics JSON (NaN
%   where the JSON has null). SDRE_SIL() runs the paper scenario (0.04 m, 1 Hz, 5 s).
%
%   OPTIONS is a struct; field names are sdre-sil's long options with '_' for '-':
%      scenario amplitude frequency duration trajectory controller q r position_filter_hz
%      deadband_compensation plant_param model_param plant_flow substeps noise seed log
%      metrics fault estop quiet
%   A value is a text, exactly as on the command line ('orifice', '2:2.5'), or a real scalar;
%   quiet and noise also take true/false. plant_param, model_param and fault take a cell
%   array of texts ({'vep=0.55', 'ven=-0.27'}, {'position:nan:2'}); plant_param and
%   model_param also take a struct of numbers (struct('beta', 1.2e9)). The table is printed
%   unless quiet is true.
%
%   Errors: sdre:unknownOption, sdre:invalidOption, sdre:unknownParameter,
%   sdre:invalidInput, sdre:nonFinite (plant or controller went non-finite),
%   sdre:setupFailed (a file could not be written), sdre:nargin, sdre:nargout.
%
%   Example:
%      [t, y, u, info] = sdre_sil(struct('position_filter_hz', 80, 'quiet', true));
%      plot(t, y); info.max_abs_error_m
%
%   See also SDRE_GAIN. Documentation: docs/octave.md.
function varargout = sdre_sil(varargin) %#ok<STOUT,INUSD>
  error('sdre:notBuilt', 'sdre_sil.mex is missing: build the CMake target sdre_octave');
end
