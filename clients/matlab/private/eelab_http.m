function [status, text, headers] = eelab_http(method, url, body, opts, accept)
% EELAB_HTTP  One HTTP request to an eelab server (internal); BODY is JSON text or ''.
%   Returns the status code, the body text and the answer's headers (a struct of lower-case
%   names with '-' as '_', e.g. headers.content_type, headers.sl_violations).
%   opts.transport:
%     'curl' - the curl program (system); every status with its body. Used under Octave, whose
%              webwrite (Octave 7) cannot send a JSON body and whose webread/webwrite drop the
%              body and the status of an error answer.
%     'web'  - webread/webwrite (MATLAB's). Their errors carry the status but not the body, so
%              an error becomes a problem with that status and MATLAB's message. Under Octave
%              only GET works (webread), and an error has no status.
  if nargin < 5
    accept = 'application/json';
  end
  if ~isempty(regexp(url, '["`$\\\s]', 'once'))
    error('eelab:usage', 'the URL has a character that is not allowed here: %s', url);
  end
  switch opts.transport
    case 'curl'
      [status, text, headers] = via_curl(method, url, body, opts, accept);
    case 'web'
      [status, text, headers] = via_web(method, url, body, opts, accept);
    otherwise
      error('eelab:usage', 'transport must be auto, curl or web, not %s', opts.transport);
  end
  if ~isempty(opts.on_response)
    opts.on_response(method, url, status, headers);
  end
end

function [status, text, headers] = via_curl(method, url, body, opts, accept)
  dir = tempname();
  mkdir(dir);
  cleaner = onCleanup(@() remove_dir(dir));
  hfile = fullfile(dir, 'request-headers');
  lines = {['Accept: ' accept]};
  if ~isempty(opts.token)
    lines{end+1} = ['Authorization: Bearer ' opts.token];
  end
  args = '';
  if ~isempty(body)
    lines{end+1} = 'Content-Type: application/json';
    bfile = fullfile(dir, 'body.json');
    write_file(bfile, body);
    args = sprintf(' --data-binary "@%s"', bfile);
  end
  write_file(hfile, sprintf('%s\n', lines{:}));
  out = fullfile(dir, 'answer');
  dump = fullfile(dir, 'answer-headers');
  % -H @file keeps the token off the command line; --max-time bounds the request.
  cmd = sprintf('curl -sS --noproxy "*" -X %s -H "@%s"%s -o "%s" -D "%s" -w "%%{http_code}" --max-time %g "%s"', ...
                method, hfile, args, out, dump, opts.timeout, url);
  [rc, printed] = system(cmd);
  if rc ~= 0
    error('eelab:transport', 'curl failed (exit %d) for %s %s: %s', rc, method, url, strtrim(printed));
  end
  status = str2double(strtrim(printed));
  text = read_file(out);
  headers = parse_headers(read_file(dump));
end

function [status, text, headers] = via_web(method, url, body, opts, accept)
  octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;
  fields = {'Accept', accept};
  if ~isempty(opts.token)
    if octave
      % Octave 7's webread takes one header field only (it flattens an m-by-2 HeaderFields and
      % then refuses it); the server's default answer is JSON anyway.
      fields = {'Authorization', ['Bearer ' opts.token]};
    else
      fields(end+1, :) = {'Authorization', ['Bearer ' opts.token]};
    end
  end
  o = weboptions('ContentType', 'text', 'Timeout', opts.timeout, 'HeaderFields', fields);
  headers = struct();
  status = 200;
  try
    if strcmp(method, 'GET')
      text = webread(url, o);
    elseif octave
      error('eelab:transport', ['Octave''s webwrite cannot send a JSON body (it form-encodes it): ' ...
            'use the curl transport for %s'], method);
    else
      o.MediaType = 'application/json';
      o.RequestMethod = lower(method);
      if isempty(body)
        body = '{}';
      end
      text = webwrite(url, body, o);
    end
  catch err
    if strcmp(err.identifier, 'eelab:transport')
      rethrow(err);
    end
    % MATLAB: MATLAB:webservices:HTTP422StatusCodeError etc.; Octave gives no status.
    tok = regexp(err.identifier, 'HTTP(\d+)', 'tokens', 'once');
    if isempty(tok)
      status = 0;
    else
      status = str2double(tok{1});
    end
    text = sprintf('{"type":"about:blank","title":"HTTP %d","status":%d,"detail":%s}', ...
                   status, status, jsonencode(err.message));
  end
  if isnumeric(text)
    text = char(text(:)');
  end
end

function h = parse_headers(raw)
  h = struct();
  blocks = regexp(raw, '\r?\n\r?\n', 'split');
  blocks = blocks(~cellfun(@isempty, strtrim(blocks)));
  if isempty(blocks)
    return;
  end
  lines = regexp(blocks{end}, '\r?\n', 'split');  % the last answer (after any 100 Continue)
  for i = 2:numel(lines)
    tok = regexp(lines{i}, '^([^:]+):\s*(.*)$', 'tokens', 'once');
    if ~isempty(tok)
      name = strrep(lower(strtrim(tok{1})), '-', '_');
      if isvarname(name)
        h.(name) = strtrim(tok{2});
      end
    end
  end
end

function write_file(path, text)
  fid = fopen(path, 'w');
  fwrite(fid, unicode2native(text, 'UTF-8'));
  fclose(fid);
end

function text = read_file(path)
  text = '';
  fid = fopen(path, 'r');
  if fid < 0
    return;
  end
  bytes = fread(fid, Inf, 'uint8=>uint8')';
  fclose(fid);
  text = native2unicode(bytes, 'UTF-8');
end

function remove_dir(dir)
  if exist(dir, 'dir')
    if exist('OCTAVE_VERSION', 'builtin') ~= 0
      confirm_recursive_rmdir(false, 'local');
    end
    rmdir(dir, 's');
  end
end
