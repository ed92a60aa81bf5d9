function [doc, status, headers] = eelab_request(base_url, method, path, body, varargin)
% EELAB_REQUEST  One request to eelab's REST API (api/openapi.yaml); the JSON answer decoded.
%   doc = eelab_request('http://127.0.0.1:8080', 'GET', '/api/v1/health')
%   run = eelab_request(url, 'PATCH', ['/api/v1/runs/' id], struct('tags', {{'thesis'}}))
%   BODY: a struct (sent with jsonencode), JSON text, or [] for none. PATH may carry a query.
%   Options (name/value): 'token', 'timeout' (s), 'transport', 'on_response', 'accept'
%   ('text/csv' returns the text as is).
%   An answer with status >= 400 raises an error with identifier eelab:http<status> whose
%   message lists every bad field; eelab_problem(err) returns the problem document (a struct:
%   type, title, status, detail, errors(i).field/.value/.limit).
  if nargin < 4
    body = [];
  end
  [opts, rest] = eelab_options(varargin, struct('accept', 'application/json'));
  if ~isempty(rest)
    error('eelab:usage', 'unknown option %s', rest{1});
  end
  if isstruct(body) || iscell(body) || (isnumeric(body) && ~isempty(body))
    text = jsonencode(body);
  elseif ischar(body)
    text = body;
  else
    text = '';
  end
  base = regexprep(base_url, '/+$', '');
  if isempty(regexp(base, '^https?://[A-Za-z0-9.\-\[\]:]+(/[A-Za-z0-9._~/\-]*)?$', 'once'))
    error('eelab:usage', 'base_url must be http(s)://host[:port][/path], not %s', base_url);
  end
  url = [base path];
  [status, answer, headers] = eelab_http(upper(method), url, text, opts, opts.accept);
  ctype = '';
  if isfield(headers, 'content_type')
    ctype = lower(headers.content_type);
  end
  if status >= 400 || status == 0
    problem = [];
    try
      problem = jsondecode(answer);
    catch
    end
    if ~isstruct(problem) || ~isfield(problem, 'status')
      problem = struct('type', 'about:blank', 'title', sprintf('HTTP %d', status), ...
                       'status', status, 'detail', answer(1:min(end, 500)));
    end
    raise_problem(problem, upper(method), url);
  end
  if isempty(answer)
    doc = [];
  elseif strcmp(opts.accept, 'application/json') && (isempty(ctype) || ~isempty(strfind(ctype, 'json')))
    doc = jsondecode(answer);
  else
    doc = answer;
  end
end

function raise_problem(p, method, url)
  msg = sprintf('eelab: %d %s (%s %s)', p.status, field_or(p, 'title', ''), method, url);
  detail = field_or(p, 'detail', '');
  if ~isempty(detail)
    msg = [msg ': ' detail];
  end
  if isfield(p, 'errors') && ~isempty(p.errors)
    errs = p.errors;
    if iscell(errs)
      errs = [errs{:}];
    end
    for i = 1:numel(errs)
      msg = sprintf('%s\n  %s = %s: %s', msg, errs(i).field, jsonencode(errs(i).value), errs(i).limit);
    end
  end
  % The whole document on the last line: eelab_problem(err) reads it back.
  msg = sprintf('%s\nproblem: %s', msg, jsonencode(p));
  error(struct('identifier', sprintf('eelab:http%d', p.status), 'message', msg));
end

function v = field_or(s, name, default)
  if isfield(s, name) && ~isempty(s.(name))
    v = s.(name);
  else
    v = default;
  end
end
