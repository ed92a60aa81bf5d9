function [opts, rest] = eelab_options(args, extra)
% EELAB_OPTIONS  Name/value options common to the eelab_* functions (internal).
%   [opts, rest] = eelab_options(varargin, extra) takes the known names out of ARGS (a cell of
%   name/value pairs, or one struct) and returns the others in REST (e.g. eelab_runs' filters).
%   EXTRA is a struct of further defaults the caller knows.
%     token        bearer token of a server run with --auth-token-file ('' none)
%     timeout      seconds for one HTTP request (30)
%     wait_timeout seconds a wait for a run or sweep may take (600)
%     transport    'auto' (MATLAB: 'web' = webread/webwrite; Octave: 'curl'), 'web' or 'curl'
%     on_response  function handle called as f(method, url, status, headers) after each answer
  opts = struct('token', '', 'timeout', 30, 'wait_timeout', 600, 'transport', 'auto', ...
                'on_response', []);
  if nargin > 1
    names = fieldnames(extra);
    for i = 1:numel(names)
      opts.(names{i}) = extra.(names{i});
    end
  end
  if numel(args) == 1 && isstruct(args{1})
    s = args{1};
    names = fieldnames(s);
    args = cell(1, 2 * numel(names));
    for i = 1:numel(names)
      args{2*i-1} = names{i};
      args{2*i} = s.(names{i});
    end
  end
  if mod(numel(args), 2) ~= 0
    error('eelab:usage', 'options must be name/value pairs');
  end
  rest = {};
  for i = 1:2:numel(args)
    name = args{i};
    if ~ischar(name)
      error('eelab:usage', 'option names must be strings');
    end
    if isfield(opts, name)
      opts.(name) = args{i+1};
    else
      rest(end+1:end+2) = {name, args{i+1}};
    end
  end
  if strcmp(opts.transport, 'auto')
    if exist('OCTAVE_VERSION', 'builtin') ~= 0
      opts.transport = 'curl';
    else
      opts.transport = 'web';
    end
  end
end
