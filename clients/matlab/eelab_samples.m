function s = eelab_samples(base_url, run_id, varargin)
% EELAB_SAMPLES  A finished run's stored time series, one column vector per field.
%   s = eelab_samples('http://127.0.0.1:8080', run.id);  plot(s.t_s, s.energy_j)
%   Fields: t_s [s], x_m, y_m, z_m [m], roll_deg, pitch_deg, yaw_deg [deg], speed_m_s [m/s],
%   power_w [W], energy_j [J, cumulative], distance_m [m], at the run's output.rate_hz.
%   Options: 'every' (keep every N-th sample and the last, default 1), 'token', 'timeout',
%   'transport', 'on_response'. A run that has not finished is an eelab:http409 error.
  [opts, rest] = eelab_options(varargin, struct('every', 1));
  if ~isempty(rest)
    error('eelab:usage', 'unknown option %s', rest{1});
  end
  target = sprintf('/api/v1/runs/%s/samples?format=json', eelab_urlencode(run_id));
  if opts.every ~= 1
    target = sprintf('%s&every=%d', target, opts.every);
  end
  doc = eelab_request(base_url, 'GET', target, [], 'token', opts.token, 'timeout', opts.timeout, ...
                      'transport', opts.transport, 'on_response', opts.on_response);
  cols = doc.columns;
  data = doc.rows;
  if iscell(data)
    data = cell2mat(cellfun(@(r) r(:)', data, 'UniformOutput', false));
  end
  if isempty(data)
    data = zeros(0, numel(cols));
  end
  s = struct();
  for j = 1:numel(cols)
    s.(cols{j}) = data(:, j);
  end
end
