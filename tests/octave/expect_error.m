function expect_error(id, code)
%EXPECT_ERROR  Fail unless evaluating CODE in the caller raises an error with identifier ID.
  try
    evalin('caller', code);
  catch err
    if ~strcmp(err.identifier, id)
      error('test:wrongError', '%s: identifier ''%s'' (%s), expected ''%s''', code, ...
            err.identifier, err.message, id);
    end
    return;
  end
  error('test:noError', '%s: no error, expected ''%s''', code, id);
end
