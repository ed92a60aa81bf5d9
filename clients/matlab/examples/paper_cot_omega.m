% PAPER_COT_OMEGA  The paper's Fig. 4b / 6b as a slice: COT against the gait frequency omega for
%   n = 10 links, lateral undulation and eel-like motion (alpha = 30 deg, delta = 40 deg, 4 m),
%   saved as a 640 x 480 PNG and a CSV. The paper's sub-figure b sweeps omega over 90..210 deg/s
%   (and delta over 30..90 deg) with alpha = 30 deg (data/paper_grids.json); this is the
%   delta = 40 deg line of both patterns, 2 x 5 runs on the server.
%     EELAB_URL=http://127.0.0.1:8080 octave-cli paper_cot_omega.m
%   Environment: EELAB_URL (default http://127.0.0.1:8080), EELAB_TOKEN, EELAB_OUT (folder, default .).
here = fileparts(mfilename('fullpath'));
addpath(fullfile(here, '..'));
url = getenv('EELAB_URL');
if isempty(url), url = 'http://127.0.0.1:8080'; end
out = getenv('EELAB_OUT');
if isempty(out), out = '.'; end

base = struct('robot', 'snake', 'snake', struct('links', 10), ...
              'gait', struct('alpha_deg', 30, 'delta_deg', 40), ...
              'stop', struct('distance_m', 4), 'output', struct('rate_hz', 0));
axes_ = struct('path', {'gait.pattern', 'gait.omega_deg_s'}, ...
               'values', {{'lateral', 'eel'}, []}, ...
               'range', {[], struct('from', 90, 'to', 210, 'count', 5)});
rows = eelab_sweep(url, base, axes_, 'token', getenv('EELAB_TOKEN'), ...
                   'progress', @(s) fprintf(2, '  %d/%d runs\n', s.done, s.total));

pts = [rows.point];
pattern = {pts.gait_pattern};
omega = [pts.gait_omega_deg_s];
cot = NaN(1, numel(rows));  % a point whose run did not move has no COT
for i = 1:numel(rows)
  if ~isempty(rows(i).cot), cot(i) = rows(i).cot; end
end

fid = fopen(fullfile(out, 'cot_omega_octave.csv'), 'w');
fprintf(fid, 'pattern,omega_deg_s,cot,energy_j,time_s,status,run_id\n');
for i = 1:numel(rows)
  fprintf(fid, '%s,%.17g,%.17g,%.17g,%.17g,%s,%s\n', pattern{i}, omega(i), cot(i), ...
          rows(i).energy_j, rows(i).time_s, rows(i).status, rows(i).run_id);
end
fclose(fid);

octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;
device = '-dpng';
if octave && ~any(strcmp(available_graphics_toolkits(), 'qt'))
  % octave-cli has no on-screen toolkit: gnuplot draws off screen, pngcairo writes the PNG.
  warning('off', 'Octave:gnuplot-graphics');
  graphics_toolkit('gnuplot');
  device = '-dpngcairo';
end
f = figure('visible', 'off', 'position', [0 0 640 480]);
if ~octave
  % MATLAB prints the paper size at -r dots per inch: 6.4 x 4.8 in at 100 dpi = 640 x 480 px.
  % (Octave's gnuplot printing takes the figure's on-screen size in pixels.)
  set(f, 'PaperUnits', 'inches', 'PaperPosition', [0 0 6.4 4.8]);
end
lat = strcmp(pattern, 'lateral');
plot(omega(lat), cot(lat), 'o-', omega(~lat), cot(~lat), 's-');
xlabel('\omega [deg/s]');
ylabel('COT = E / (m g d)');
title('n = 10, \alpha = 30 deg, \delta = 40 deg, 4 m (cf. the paper''s Fig. 4b, 6b)');
legend('lateral undulation', 'eel-like', 'location', 'northwest');
grid on;
png = fullfile(out, 'cot_omega_octave.png');
print(f, device, '-r100', png);
close(f);
for i = 1:numel(rows)
  fprintf('%-8s omega = %6.1f deg/s  COT = %.5f\n', pattern{i}, omega(i), cot(i));
end
fprintf('wrote %s\n', png);
