// web/js/mission.js: the range formula of docs/mission.md (issue 16 part 2), on results made up
// so that every figure can be worked out by hand (written next to each assertion).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { endurance, missionErrors, MISSION_DEFAULTS } from '../../web/js/mission.js';

const close = (a, b, what) => assert.ok(Math.abs(a - b) <= 1e-12 * Math.abs(b), `${what}: ${a} vs ${b}`);
const M = { battery_wh: 100, hotel_w: 5, propulsion_efficiency: 0.5, regeneration: false };
// 20 J of positive actuator work over 4 m at 0.25 m/s (8 J signed: 12 J regenerable).
const R = { energy_positive_j: 20, energy_j: 8, distance_m: 4, mean_speed_m_s: 0.25 };

test('no regeneration: e_p = 20 / 0.5 / 4 = 10 J/m, e_h = 5 / 0.25 = 20 J/m, range = 360000 / 30 = 12000 m', () => {
  const e = endurance(R, M);
  close(e.propulsion_energy_j, 20, 'E');
  close(e.propulsion_j_per_m, 10, 'e_p');
  close(e.hotel_j_per_m, 20, 'e_h');
  close(e.total_j_per_m, 30, 'total');
  close(e.range_m, 12000, 'range');
  close(e.endurance_s, 48000, 'endurance = 12000 / 0.25');
  close(e.hotel_share, 2 / 3, 'hotel share = 20 / 30');
});

test('regeneration uses the signed energy: e_p = 8 / 0.5 / 4 = 4 J/m, range = 360000 / 24 = 15000 m', () => {
  const e = endurance(R, { ...M, regeneration: true });
  close(e.propulsion_j_per_m, 4, 'e_p');
  close(e.range_m, 15000, 'range');
});

test('no hotel load: range = 360000 / 10 = 36000 m, hotel share 0; a larger battery scales the range', () => {
  close(endurance(R, { ...M, hotel_w: 0 }).range_m, 36000, 'range');
  assert.equal(endurance(R, { ...M, hotel_w: 0 }).hotel_share, 0);
  close(endurance(R, { ...M, battery_wh: 250 }).range_m, 30000, 'range at 250 Wh = 900000 / 30');
  // η = 0.25 doubles e_p: 20 + 20 = 40 J/m, 9000 m.
  close(endurance(R, { ...M, propulsion_efficiency: 0.25 }).range_m, 9000, 'range at η 0.25');
});

test('no range for a swim that did not move or gained energy', () => {
  assert.equal(endurance({ ...R, distance_m: 0 }, M).range_m, null);
  assert.equal(endurance({ ...R, mean_speed_m_s: 0 }, M).range_m, null);
  assert.equal(endurance({ ...R, energy_j: -100 }, { ...M, regeneration: true }).range_m, null); // -50 + 20 < 0
  assert.equal(endurance(null, M).range_m, null);
});

test('the limits of docs/mission.md', () => {
  assert.deepEqual(missionErrors(MISSION_DEFAULTS), {});
  assert.deepEqual(Object.keys(missionErrors({ battery_wh: 0, hotel_w: -1, propulsion_efficiency: 1.5 })).sort(), ['battery_wh', 'hotel_w', 'propulsion_efficiency']);
  assert.deepEqual(missionErrors({ battery_wh: 1e9, hotel_w: 0, propulsion_efficiency: 1 }), {});
  assert.deepEqual(Object.keys(missionErrors({ battery_wh: NaN, hotel_w: 5, propulsion_efficiency: 0.5 })), ['battery_wh']);
});
