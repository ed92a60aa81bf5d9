function [result, run] = eelab_simulate(base_url, request, varargin)
% EELAB_SIMULATE  Run one simulation on an eelab server and wait for its result.
%   r = eelab_simulate('http://127.0.0.1:8080', struct('robot', 'snake'))
%   [r, run] = eelab_simulate(url, req, 'token', tok, 'wait_timeout', 600)
%   REQUEST: a run request as a struct (omitted fields take the paper's defaults; see
%   `eelab simulate --help`), e.g. struct('gait', struct('pattern', 'eel', 'omega_deg_s', 90)).
%   Vectors such as snake.current_m_s are row vectors ([0 0]); a one-element list must be a
%   cell ({90}) to stay a JSON array.
%   RESULT: the run's result struct: status ('completed', 'time_limit', 'diverged'), time_s [s],
%   distance_m [m], energy_j [J] (the paper's signed energy), cot (E/(m g d)), mass_kg [kg],
%   mean_power_w [W], mean_speed_m_s [m/s], energy_balance_residual, solver, final, ...
%   RUN: the whole run document (id, status, normalized_request, result, ...).
%   Options: 'token', 'timeout' (s per request), 'wait_timeout' (s, default 600),
%   'wait' (default true; false returns result = [] and the queued run), 'transport',
%   'on_response'. Errors: identifier eelab:http<status>, see eelab_problem.
  [opts, rest] = eelab_options(varargin, struct('wait', true, 'poll', 0.05));
  if ~isempty(rest)
    error('eelab:usage', 'unknown option %s', rest{1});
  end
  pass = {'token', opts.token, 'timeout', opts.timeout, 'transport', opts.transport, ...
          'on_response', opts.on_response};
  run = eelab_request(base_url, 'POST', '/api/v1/runs', request, pass{:});
  result = [];
  if ~opts.wait
    return;
  end
  final = {'completed', 'time_limit', 'diverged', 'failed', 'cancelled'};
  t0 = tic;
  delay = opts.poll;
  while ~any(strcmp(run.status, final))
    if toc(t0) + delay > opts.wait_timeout
      error('eelab:timeout', 'run %s is still %s after %g s', run.id, run.status, opts.wait_timeout);
    end
    pause(delay);
    delay = min(2 * delay, 0.5);
    run = eelab_request(base_url, 'GET', ['/api/v1/runs/' run.id], [], pass{:});
  end
  result = run.result;
end
