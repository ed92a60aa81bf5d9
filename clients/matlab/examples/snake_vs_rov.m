% SNAKE_VS_ROV  Snake robot against ROV over the paper's 4 m: time [s], energy [J] and COT of the
%   paper's snake (n = 10, alpha = 30 deg, omega = 120 deg/s, delta = 40 deg; lateral and
%   eel-like) and the paper's ROV for tau_x = 2000..8000 N (sect. 5.3), printed and written to a
%   CSV. The ROV energies are the physical integral of tau . nu; the paper printed 40.06 times
%   these (docs/model.md).
%   Environment: EELAB_URL (default http://127.0.0.1:8080), EELAB_TOKEN, EELAB_OUT (folder, default .).
here = fileparts(mfilename('fullpath'));
addpath(fullfile(here, '..'));
url = getenv('EELAB_URL');
if isempty(url), url = 'http://127.0.0.1:8080'; end
out = getenv('EELAB_OUT');
if isempty(out), out = '.'; end
tok = {'token', getenv('EELAB_TOKEN')};

presets = eelab_request(url, 'GET', '/api/v1/presets', [], tok{:});
label = {};
runs = {};
for pattern = {'lateral', 'eel'}
  req = presets.snake;
  req.gait.pattern = pattern{1};
  req.output.rate_hz = 0;
  [~, run] = eelab_simulate(url, req, tok{:});
  label{end+1} = ['snake n=10 ' pattern{1}];  %#ok<SAGROW>
  runs{end+1} = run;  %#ok<SAGROW>
end
rov = presets.rov;
rov.output.rate_hz = 0;
rows = eelab_sweep(url, rov, struct('path', 'thrust.tau[0]', 'values', [2000 4000 6000 8000]), tok{:});
for i = 1:numel(rows)
  label{end+1} = sprintf('rov tau_x=%g N', rows(i).point.thrust_tau_0_);  %#ok<SAGROW>
  runs{end+1} = eelab_request(url, 'GET', ['/api/v1/runs/' rows(i).run_id], [], tok{:});  %#ok<SAGROW>
end

csv = fullfile(out, 'snake_vs_rov_octave.csv');
fid = fopen(csv, 'w');
fprintf(fid, 'setting,status,distance_m,time_s,energy_j,mass_kg,cot,run_id\n');
fprintf('%-22s %9s %12s %9s\n', 'setting', 'time [s]', 'energy [J]', 'COT');
for i = 1:numel(runs)
  r = runs{i}.result;
  fprintf(fid, '%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n', label{i}, r.status, r.distance_m, ...
          r.time_s, r.energy_j, r.mass_kg, r.cot, runs{i}.id);
  fprintf('%-22s %9.2f %12.4f %9.5f\n', label{i}, r.time_s, r.energy_j, r.cot);
end
fclose(fid);
fprintf('wrote %s\n', csv);
