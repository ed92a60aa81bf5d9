% THESIS_RUNS_CSV  Every run tagged 'thesis' (all pages) into one CSV: the gait or thrust and the
%   result's numbers (time_s [s], distance_m [m], energy_j [J], cot, mean_speed_m_s [m/s]).
%   Environment: EELAB_URL (default http://127.0.0.1:8080), EELAB_TOKEN, EELAB_TAG (default
%   thesis), EELAB_PAGE_SIZE (runs per request, default 100), EELAB_OUT (folder, default .).
here = fileparts(mfilename('fullpath'));
addpath(fullfile(here, '..'));
url = getenv('EELAB_URL');
if isempty(url), url = 'http://127.0.0.1:8080'; end
out = getenv('EELAB_OUT');
if isempty(out), out = '.'; end
tag = getenv('EELAB_TAG');
if isempty(tag), tag = 'thesis'; end

page = str2double(getenv('EELAB_PAGE_SIZE'));
if isnan(page), page = 100; end
runs = eelab_runs(url, 'tag', tag, 'sort', 'created_at', 'page_size', page, 'token', getenv('EELAB_TOKEN'));
cols = {'id', 'created_at', 'robot', 'status', 'links', 'pattern', 'alpha_deg', 'omega_deg_s', ...
        'delta_deg', 'gamma_deg', 'tau_x_n', 'time_s', 'distance_m', 'energy_j', 'cot', ...
        'mean_power_w', 'mean_speed_m_s', 'note'};
csv = fullfile(out, 'thesis_octave.csv');
fid = fopen(csv, 'w');
fprintf(fid, '%s\n', strjoin(cols, ','));
for i = 1:numel(runs)
  cells = cell(1, numel(cols));
  for j = 1:numel(cols)
    v = runs(i).(cols{j});
    if isempty(v)
      cells{j} = '';
    elseif ischar(v)
      cells{j} = ['"' strrep(v, '"', '""') '"'];
    else
      cells{j} = sprintf('%.17g', v);
    end
  end
  fprintf(fid, '%s\n', strjoin(cells, ','));
end
fclose(fid);
fprintf('wrote %d runs tagged %s to %s\n', numel(runs), tag, csv);
