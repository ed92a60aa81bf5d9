function s = eelab_urlencode(v)
% EELAB_URLENCODE  A query value as percent-encoded text (internal): numbers with 17
%   significant digits, logicals as true/false, text UTF-8 with every byte outside
%   A-Z a-z 0-9 - . _ ~ percent-encoded.
  if islogical(v)
    if v
      s = 'true';
    else
      s = 'false';
    end
    return;
  elseif isnumeric(v)
    if ~isscalar(v) || ~isfinite(v)
      error('eelab:usage', 'a query value must be one finite number');
    end
    s = sprintf('%.17g', v);
    return;
  elseif ~ischar(v)
    error('eelab:usage', 'a query value must be text, a number or a logical');
  end
  bytes = unicode2native(v, 'UTF-8');
  s = '';
  for b = bytes
    c = char(b);
    if (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || any(c == '-._~')
      s(end+1) = c;  %#ok<AGROW>
    else
      s = [s sprintf('%%%02X', b)];  %#ok<AGROW>
    end
  end
end
