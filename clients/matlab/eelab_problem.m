function p = eelab_problem(err)
% EELAB_PROBLEM  The problem document (RFC 9457) of an error raised by an eelab_* function.
%   try
%     r = eelab_simulate(url, struct('gait', struct('alpha_deg', 500)));
%   catch err
%     p = eelab_problem(err);   % p.status = 422, p.errors(1).field = 'gait.alpha_deg', ...
%   end
%   Returns [] for an error that is not an answer of the server (e.g. no server listening:
%   identifier eelab:transport).
  p = [];
  if isempty(regexp(err.identifier, '^eelab:http\d+$', 'once'))
    return;
  end
  tok = regexp(err.message, '^problem: (.*)$', 'tokens', 'once', 'lineanchors', 'dotexceptnewline');
  if isempty(tok)
    return;
  end
  p = jsondecode(tok{1});
  if isfield(p, 'errors') && iscell(p.errors)
    p.errors = [p.errors{:}];
  end
end
