// The mission figures of docs/mission.md in the browser: what a swim means for a robot on a
// battery, so the Optimise view can recolour a front by range for any battery and hotel load
// without running anything again. The server computes the same figures (result.endurance) when
// a request carries a `mission`; tests/web/mission.test.mjs checks this one against hand-worked
// values and tests/e2e/optimize.spec.mjs against the server's. No DOM here.

export const MISSION_DEFAULTS = Object.freeze({ battery_wh: 100, hotel_w: 5, propulsion_efficiency: 0.5, regeneration: false });

/** The limits docs/mission.md states, as messages by field (empty when the mission is valid). */
export function missionErrors(m) {
  const errors = {};
  const num = (x) => typeof x === 'number' && Number.isFinite(x);
  if (!num(m.battery_wh) || m.battery_wh <= 0 || m.battery_wh > 1e9) errors.battery_wh = 'battery_wh: 0 < x <= 1e9 Wh';
  if (!num(m.hotel_w) || m.hotel_w < 0 || m.hotel_w > 1e9) errors.hotel_w = 'hotel_w: 0 <= x <= 1e9 W';
  if (!num(m.propulsion_efficiency) || m.propulsion_efficiency <= 0 || m.propulsion_efficiency > 1) errors.propulsion_efficiency = 'propulsion_efficiency: 0 < η <= 1';
  return errors;
}

/**
 * The endurance figures of one result ({energy_positive_j, energy_j, distance_m, mean_speed_m_s})
 * under mission m: E = energy_positive_j (energy_j with regeneration), e_p = E / η / d,
 * e_h = hotel_w / v, range = battery_wh · 3600 / (e_p + e_h), endurance = range / v,
 * hotel share = e_h / (e_p + e_h). A swim that did not move, or that gained energy overall, has
 * no range (null figures), as on the server.
 */
export function endurance(result, m) {
  const E = m.regeneration ? result?.energy_j : result?.energy_positive_j;
  const d = result?.distance_m, v = result?.mean_speed_m_s;
  const none = { propulsion_energy_j: E ?? null, propulsion_j_per_m: null, hotel_j_per_m: null, total_j_per_m: null, range_m: null, endurance_s: null, hotel_share: null };
  if (typeof E !== 'number' || !(d > 0) || !(v > 0)) return none;
  const ep = E / m.propulsion_efficiency / d;
  const eh = m.hotel_w / v;
  const total = ep + eh;
  if (!(total > 0)) return none;
  const range = (m.battery_wh * 3600) / total;
  return { propulsion_energy_j: E, propulsion_j_per_m: ep, hotel_j_per_m: eh, total_j_per_m: total, range_m: range, endurance_s: range / v, hotel_share: eh / total };
}
