// A hand-written excerpt of GET /api/v1/robots in the shape api/robot_registry.cpp serves: a snake
// with an integer, a choice, a list and numbers, an ROV with two vectors and a matrix. Labels,
// units and the dashboard hints (symbol, sweep, base, live, axis) are the descriptors'
// (api/snake_robot.cpp, api/rov_robot.cpp), except kp's symbol, made different from its key.
const num = (path, key, label, unit, dflt, extra = {}) => ({ path, key, label, unit, type: 'number', form: true, default: dflt, ...extra });
export const REGISTRY = {
  robots: [
    {
      name: 'snake', title: 'Snake robot (n-link, swimming)', default_metric: 'euclidean',
      fields: [
        { path: 'snake.links', key: 'links', label: 'Links', unit: 'count', type: 'integer', form: true, default: 10, minimum: 2, maximum: 200,
          symbol: 'n', sweep: { list: '5, 10, 20' }, base: true, axis: 'links' },
        { path: 'gait.pattern', key: 'pattern', label: 'Gait pattern', unit: '', type: 'choice', form: true, default: 'lateral', choices: [{ value: 'lateral', label: 'lateral undulation' }],
          symbol: 'pattern', sweep: { list: 'lateral, eel' }, base: { choices: ['lateral', 'eel'] } },
        { path: 'gait.profile', key: 'profile', label: 'Amplitude profile', unit: '', type: 'list', form: true, default: null },
        num('gait.alpha_deg', 'alpha', 'α amplitude', 'deg', 30,
          { symbol: 'α', sweep: { from: 20, to: 40, count: 3, first: true }, live: { min: 0, max: 90, step: 1, id: 'alpha', blend_s: 0.5 } }),
        num('gait.omega_deg_s', 'omega', 'ω angular frequency', 'deg/s', 120,
          { symbol: 'ω', sweep: { from: 60, to: 180, count: 3, first: true }, live: { min: 10, max: 360, step: 5, id: 'omega', blend_s: 0.5 } }),
        num('snake.kp', 'kp', 'kp joint gain', 'N·m/rad', 200, { symbol: 'K_p', sweep: { from: 100, to: 300, count: 3 } }),
        num('snake.current_m_s[0]', 'vx', 'Current Vx', 'm/s', 0),
      ],
    },
    {
      name: 'rov', title: 'ROV (6-DOF)', default_metric: 'rise',
      fields: [
        { path: 'thrust.tau', key: 'rov-tau', label: 'Thrust τ', unit: 'N, N, N, N·m, N·m, N·m', type: 'vector', form: true, default: [2000, 0, 0, 0, 0, 0],
          parts: ['τ₁ surge force X', 'τ₂ sway force Y', 'τ₃ heave force Z', 'τ₄ roll moment K', 'τ₅ pitch moment M', 'τ₆ yaw moment N']
            .map((label, i) => ({ label, unit: i < 3 ? 'N' : 'N·m' })),
          symbol: ['τx', 'τy', 'τz', 'τK', 'τM', 'τN'],
          sweep: [{ from: 1000, to: 4000, count: 4, first: true }, ...Array(2).fill({ from: -500, to: 500, count: 3 }), ...Array(3).fill({ from: -100, to: 100, count: 3 })],
          live: [{ min: -5000, max: 5000, step: 100, id: 'taux', label: 'τx surge thrust' }, null, null, null, null, null] },
        { path: 'initial.pose', key: 'rov-pose', label: 'Initial pose', unit: 'm', type: 'vector', form: true, default: [0, 0, 0, 0, 0, 0],
          parts: ['x', 'y', 'z', 'roll', 'pitch', 'yaw'].map((label) => ({ label, unit: 'm' })) },
        { path: 'rov.M', key: 'M', label: 'Inertia matrix M', unit: 'kg', type: 'matrix', form: false, default: [[1]] },
      ],
    },
  ],
};

/** A fetch that answers /api/v1/robots with REGISTRY and counts its calls. */
export function serveRegistry() {
  const calls = [];
  globalThis.fetch = async (path) => {
    calls.push(path);
    return { status: 200, ok: true, headers: { get: () => 'application/json' }, json: async () => structuredClone(REGISTRY) };
  };
  return calls;
}
