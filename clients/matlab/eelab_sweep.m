function [rows, results, sweep] = eelab_sweep(base_url, base, axes, varargin)
% EELAB_SWEEP  Run a sweep (every point of BASE x AXES as a stored run) and wait for it.
%   axes = struct('path', {'gait.pattern', 'gait.omega_deg_s'}, ...
%                 'values', {{'lateral', 'eel'}, {90, 120, 150}});
%   rows = eelab_sweep('http://127.0.0.1:8080', struct('robot', 'snake'), axes)
%   BASE: a run request (struct). AXES: a struct array with path and values (a cell or a
%   vector; a one-element list must be a cell) or range (struct with from, to and step or
%   count); the first axis varies slowest.
%   ROWS: a struct array in grid order, one per finished point: index, point (a struct of
%   axis values; the path's dots become '_', e.g. point.gait_omega_deg_s), run_id, status,
%   time_s [s], distance_m [m], energy_j [J], cot, mean_power_w [W], mean_speed_m_s [m/s].
%   RESULTS: the whole results document; SWEEP: the final sweep (status, total, done, failed).
%   Options: 'progress' (function handle called as f(sweep) at each poll: sweep.done,
%   sweep.total, sweep.progress 0..1, sweep.eta_s [s]), 'poll' (s, 0.25), 'wait_timeout'
%   (s, 600), 'token', 'timeout', 'transport', 'on_response'.
  [opts, rest] = eelab_options(varargin, struct('progress', [], 'poll', 0.25));
  if ~isempty(rest)
    error('eelab:usage', 'unknown option %s', rest{1});
  end
  pass = {'token', opts.token, 'timeout', opts.timeout, 'transport', opts.transport, ...
          'on_response', opts.on_response};
  spec = struct('base', base, 'axes', {axis_cells(axes)});
  sweep = eelab_request(base_url, 'POST', '/api/v1/sweeps', spec, pass{:});
  final = {'completed', 'cancelled', 'failed'};
  t0 = tic;
  while true
    sweep = eelab_request(base_url, 'GET', ['/api/v1/sweeps/' sweep.id], [], pass{:});
    if ~isempty(opts.progress)
      opts.progress(sweep);
    end
    if any(strcmp(sweep.status, final))
      break;
    end
    if toc(t0) + opts.poll > opts.wait_timeout
      error('eelab:timeout', 'sweep %s is still %s (%d/%d) after %g s', sweep.id, sweep.status, ...
            sweep.done, sweep.total, opts.wait_timeout);
    end
    pause(opts.poll);
  end
  results = eelab_request(base_url, 'GET', ['/api/v1/sweeps/' sweep.id '/results'], [], pass{:});
  rows = results.rows;
  if iscell(rows)
    rows = [rows{:}];
  end
  rows = rows(:);
end

function c = axis_cells(axes)
  % jsonencode makes a 1-element struct array an object, not an array: send a cell of axes.
  c = cell(1, numel(axes));
  for i = 1:numel(axes)
    a = axes(i);
    if isfield(a, 'values') && ~isempty(a.values) && isnumeric(a.values)
      a.values = num2cell(a.values(:)');  % always a JSON array
    end
    if isfield(a, 'values') && isempty(a.values)
      a = rmfield(a, 'values');
    end
    if isfield(a, 'range') && isempty(a.range)
      a = rmfield(a, 'range');
    end
    c{i} = a;
  end
end
