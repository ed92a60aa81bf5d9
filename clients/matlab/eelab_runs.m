function [runs, total] = eelab_runs(base_url, varargin)
% EELAB_RUNS  Every stored run matching the filters, all pages (cursor pagination).
%   runs = eelab_runs('http://127.0.0.1:8080', 'tag', 'thesis')
%   runs = eelab_runs(url, 'robot', 'snake', 'links', 10, 'cot_max', 0.1, 'sort', '-cot')
%   Filters (AND; api/openapi.yaml): robot, status, links, pattern, solver_method, sweep_id,
%   tag, q, created_after, created_before, <field>_min / <field>_max for links, alpha_deg,
%   omega_deg_s, delta_deg, gamma_deg, tau_x_n, rtol, distance_m, time_s, energy_j, cot,
%   mean_power_w, mean_speed_m_s, energy_balance_residual; sort (e.g. '-cot').
%   RUNS: a struct array of run summaries (id, status, robot, created_at, tags, links, pattern,
%   alpha_deg, omega_deg_s [deg/s], ..., time_s [s], energy_j [J], cot); a field that is null
%   is []. In MATLAB, struct2table(runs) makes a table (Octave 7 has no tables).
%   TOTAL: the number of matching runs the server counted.
%   Options: 'page_size' (1..500, default 50), 'max_pages' (default 10000), 'token',
%   'timeout', 'transport', 'on_response'.
  [opts, filters] = eelab_options(varargin, struct('page_size', 50, 'max_pages', 10000));
  pass = {'token', opts.token, 'timeout', opts.timeout, 'transport', opts.transport, ...
          'on_response', opts.on_response};
  query = '';
  for i = 1:2:numel(filters)
    query = [query '&' eelab_urlencode(filters{i}) '=' eelab_urlencode(filters{i+1})];
  end
  runs = [];
  cursor = '';
  total = 0;
  for page = 1:opts.max_pages
    target = sprintf('/api/v1/runs?limit=%d%s', opts.page_size, query);
    if ~isempty(cursor)
      target = [target '&cursor=' eelab_urlencode(cursor)];
    end
    doc = eelab_request(base_url, 'GET', target, [], pass{:});
    total = doc.total;
    items = doc.items;
    if iscell(items)  % summaries with different fields: make them one struct array
      items = merge_structs(items);
    end
    if isempty(runs)
      runs = items(:);
    elseif ~isempty(items)
      if isequal(sort(fieldnames(runs)), sort(fieldnames(items)))
        runs = [runs; orderfields(items(:), runs)];  %#ok<AGROW>
      else
        runs = merge_structs({runs, items(:)});
      end
    end
    if isempty(doc.next_cursor)
      return;
    end
    cursor = doc.next_cursor;
  end
  error('eelab:pages', 'more than %d pages of runs', opts.max_pages);
end

function s = merge_structs(parts)
  names = {};
  for i = 1:numel(parts)
    names = union(names, fieldnames(parts{i}));
  end
  s = [];
  for i = 1:numel(parts)
    p = parts{i};
    for k = 1:numel(p)
      e = struct();
      for j = 1:numel(names)
        if isfield(p(k), names{j})
          e.(names{j}) = p(k).(names{j});
        else
          e.(names{j}) = [];
        end
      end
      if isempty(s)
        s = e;
      else
        s(end+1, 1) = e;  %#ok<AGROW>
      end
    end
  end
end
