function test_eelab_client()
% TEST_EELAB_CLIENT  The MATLAB/Octave client (clients/matlab) against a real eelab serve,
%   through Prism's validating proxy. Run by tests/clients/matlab/test_octave.py, which starts
%   the servers and sets EELAB_PRISM, EELAB_DIRECT (the open server, through Prism and
%   directly), EELAB_TOKEN_PRISM, EELAB_TOKEN_DIRECT and EELAB_TOKEN (a server with
%   --auth-token-file and --auth-reads). Expected numbers come from the server through a
%   separate raw request (webread straight to the server), or from COT = E/(m g d) with
%   g = 9.81 m/s^2 (sim/run_result.hpp, the paper's eq. 28).
  global EELAB_SEEN
  here = fileparts(mfilename('fullpath'));
  addpath(fullfile(here, '..', '..', '..', 'clients', 'matlab'));
  prism = getenv('EELAB_PRISM');
  direct = getenv('EELAB_DIRECT');
  tprism = getenv('EELAB_TOKEN_PRISM');
  tdirect = getenv('EELAB_TOKEN_DIRECT');
  token = getenv('EELAB_TOKEN');
  assert(~isempty(prism) && ~isempty(direct) && ~isempty(token), 'the EELAB_* variables are not set');
  EELAB_SEEN = struct('n', 0, 'violations', {{}}, 'runs_gets', 0);
  hook = {'on_response', @record};
  short = struct('robot', 'snake', 'stop', struct('distance_m', 0.5), 'output', struct('rate_hz', 10), ...
                 'solver', struct('rtol', 1e-6, 'atol', 1e-6));
  g = 9.81;
  passed = 0;

  % 1. eelab_simulate waits and returns the stored result.
  [r, run] = eelab_simulate(prism, short, hook{:});
  assert(strcmp(r.status, 'completed'), 'status %s', r.status);
  raw = raw_get(direct, ['/api/v1/runs/' run.id], '');
  assert(isequal(r, raw.result), 'the result differs from a raw GET of the run');
  cot = r.energy_j / (r.mass_kg * g * r.distance_m);
  assert(abs(r.cot - cot) <= 1e-12 * abs(cot), 'COT %g is not E/(m g d) = %g', r.cot, cot);
  assert(abs(r.distance_m - 0.5) <= 1e-6, 'distance %g', r.distance_m);
  passed = passed + 1;

  % 2. Samples: the last one is the result's energy and time; every=3 keeps rows 1, 4, ... and the last.
  s = eelab_samples(prism, run.id, hook{:});
  assert(s.t_s(end) == r.time_s && s.energy_j(end) == r.energy_j, 'last sample is not the result');
  thin = eelab_samples(prism, run.id, 'every', 3, hook{:});
  idx = 1:3:numel(s.t_s);
  if idx(end) ~= numel(s.t_s)
    idx(end+1) = numel(s.t_s);
  end
  assert(isequal(thin.t_s, s.t_s(idx)), 'every=3 rows');
  passed = passed + 1;

  % 3. A 422 (straight to the server: Prism would refuse this request itself) is an error whose
  %    problem document has every bad field.
  bad = struct('robot', 'snake', 'snake', struct('links', 1), 'gait', struct('alpha_deg', 500));
  try
    eelab_simulate(direct, bad);
    error('test:fail', 'an invalid request was accepted');
  catch err
    assert(strcmp(err.identifier, 'eelab:http422'), 'identifier %s: %s', err.identifier, err.message);
    p = eelab_problem(err);
    assert(p.status == 422 && strcmp(p.type, '/problems/invalid-fields'), 'problem %s', err.message);
    fields = sort({p.errors.field});
    assert(isequal(fields, {'gait.alpha_deg', 'snake.links'}), 'fields %s', strjoin(fields, ','));
    vals = containers.Map({p.errors.field}, {p.errors.value});
    assert(vals('gait.alpha_deg') == 500 && vals('snake.links') == 1, 'values');
    assert(~isempty(strfind(err.message, 'gait.alpha_deg = 500')), 'message lists the field');
  end
  % ... and through Prism, a request only the server can refuse (profile of n-1 values).
  try
    eelab_simulate(prism, struct('snake', struct('links', 5), ...
                   'gait', struct('pattern', 'custom', 'profile', [1 1])), hook{:});
    error('test:fail', 'a profile of the wrong length was accepted');
  catch err
    p = eelab_problem(err);
    assert(~isempty(p) && p.status == 422, 'expected 422: %s', err.message);
    assert(isempty(strfind(p.type, 'stoplight')), 'Prism answered itself: %s', err.message);
    assert(strcmp(p.errors(1).field, 'gait.profile'), 'field %s', p.errors(1).field);
  end
  passed = passed + 1;

  % 4. eelab_runs over more than one page: 5 runs tagged, pages of 2.
  tag = sprintf('octave-%d', round(now * 86400 * 1000));
  ids = cell(1, 5);
  for i = 1:5
    req = short;
    req.stop.distance_m = 0.2 + 0.01 * i;
    doc = eelab_request(prism, 'POST', '/api/v1/runs', req, hook{:});
    doc = eelab_request(prism, 'PATCH', ['/api/v1/runs/' doc.id], struct('tags', {{tag}}), hook{:});
    ids{i} = doc.id;
  end
  before = EELAB_SEEN.runs_gets;
  [got, total] = eelab_runs(prism, 'tag', tag, 'sort', 'id', 'page_size', 2, hook{:});
  assert(EELAB_SEEN.runs_gets - before == 3, '%d pages for 5 runs of 2 a page', EELAB_SEEN.runs_gets - before);
  assert(total == 5 && isequal({got.id}, sort(ids)), 'the listing is not the 5 runs in id order');
  rawpage = raw_get(direct, ['/api/v1/runs?limit=1&tag=' tag], '');
  assert(rawpage.total == 5, 'raw total %d', rawpage.total);
  % webread (the 'web' transport) reads the same pages.
  viaweb = eelab_runs(direct, 'tag', tag, 'sort', 'id', 'page_size', 2, 'transport', 'web');
  assert(isequal({viaweb.id}, {got.id}), 'webread listing differs');
  passed = passed + 1;

  % 5. eelab_sweep with progress; every row is the stored run's result.
  ax = struct('path', {'gait.omega_deg_s'}, 'values', {[60 90 120]});
  [rows, results, sweep] = eelab_sweep(prism, short, ax, 'progress', @(sw) note_progress(sw), hook{:});
  assert(strcmp(sweep.status, 'completed') && numel(rows) == 3, 'sweep %s with %d rows', sweep.status, numel(rows));
  assert(isequal([rows.index], 0:2), 'rows in grid order');
  pts = [rows.point];
  assert(isequal([pts.gait_omega_deg_s], [60 90 120]), 'axis values');
  for i = 1:numel(rows)
    one = raw_get(direct, ['/api/v1/runs/' rows(i).run_id], '');
    assert(rows(i).cot == one.result.cot && rows(i).energy_j == one.result.energy_j, 'row %d', i);
  end
  global EELAB_PROGRESS
  assert(~isempty(EELAB_PROGRESS) && EELAB_PROGRESS.done == 3 && EELAB_PROGRESS.total == 3, 'progress');
  assert(strcmp(results.sweep_id, sweep.id), 'results of the sweep');
  passed = passed + 1;

  % 6. The token server (--auth-token-file, --auth-reads): 401 without, works with the token.
  try
    eelab_simulate(tprism, short, hook{:});
    error('test:fail', 'a write without the token was accepted');
  catch err
    assert(strcmp(err.identifier, 'eelab:http401'), '%s: %s', err.identifier, err.message);
    p = eelab_problem(err);
    assert(p.status == 401, 'problem status');
  end
  try
    eelab_runs(tprism, hook{:});
    error('test:fail', 'a read without the token was accepted');
  catch err
    assert(strcmp(err.identifier, 'eelab:http401'), '%s', err.identifier);
  end
  [rt, runt] = eelab_simulate(tprism, short, 'token', token, hook{:});
  assert(strcmp(rt.status, 'completed'), 'token run');
  rawt = raw_get(tdirect, ['/api/v1/runs/' runt.id], token);
  assert(isequal(rt, rawt.result), 'token run result');
  listed = eelab_runs(tprism, 'token', token, hook{:});
  assert(numel(listed) == 1 && strcmp(listed(1).id, runt.id), 'token listing');
  passed = passed + 1;

  assert(isempty(EELAB_SEEN.violations), 'Prism reported violations:\n%s', strjoin(EELAB_SEEN.violations, '\n'));
  assert(EELAB_SEEN.n > 20, 'only %d answers went through the hook', EELAB_SEEN.n);
  printf('test_eelab_client: %d groups passed, %d answers checked by Prism\n', passed, EELAB_SEEN.n);
end

function record(method, url, status, headers)
  global EELAB_SEEN
  EELAB_SEEN.n = EELAB_SEEN.n + 1;
  if isfield(headers, 'sl_violations')
    EELAB_SEEN.violations{end+1} = sprintf('%s %s -> %d: %s', method, url, status, headers.sl_violations);
  end
  if strcmp(method, 'GET') && ~isempty(strfind(url, '/api/v1/runs?'))
    EELAB_SEEN.runs_gets = EELAB_SEEN.runs_gets + 1;
  end
end

function note_progress(sw)
  global EELAB_PROGRESS
  assert(sw.progress >= 0 && sw.progress <= 1, 'progress %g', sw.progress);
  EELAB_PROGRESS = sw;
end

function doc = raw_get(base, path, token)
  % The independent reading: Octave's own webread straight to the server.
  % One header field only: Octave 7's webread refuses more (clients/matlab/README.md).
  if isempty(token)
    fields = {'Accept', 'application/json'};
  else
    fields = {'Authorization', ['Bearer ' token]};
  end
  doc = jsondecode(webread([base path], weboptions('ContentType', 'text', 'HeaderFields', fields, 'Timeout', 30)));
end
