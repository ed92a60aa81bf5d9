// A hand-written excerpt of GET /api/v1/robots in the shape api/robot_registry.cpp serves: a snake
// with an integer, a choice, a list and numbers (one with a symbol of its own), an ROV with two
// vectors and a matrix. Labels and units are the descriptors' (api/snake_robot.cpp, api/rov_robot.cpp).
const num = (path, key, label, unit, dflt, extra = {}) => ({ path, key, label, unit, type: 'number', form: true, default: dflt, ...extra });
export const REGISTRY = {
  robots: [
    {
      name: 'snake', title: 'Snake robot (n-link, swimming)', default_metric: 'euclidean',
      fields: [
        { path: 'snake.links', key: 'links', label: 'Links', unit: 'count', type: 'integer', form: true, default: 10, minimum: 2, maximum: 200 },
        { path: 'gait.pattern', key: 'pattern', label: 'Gait pattern', unit: '', type: 'choice', form: true, default: 'lateral', choices: [{ value: 'lateral', label: 'lateral undulation' }] },
        { path: 'gait.profile', key: 'profile', label: 'Amplitude profile', unit: '', type: 'list', form: true, default: null },
        num('gait.alpha_deg', 'alpha', 'α amplitude', 'deg', 30),
        num('gait.omega_deg_s', 'omega', 'ω angular frequency', 'deg/s', 120),
        num('snake.kp', 'kp', 'kp joint gain', 'N·m/rad', 200, { symbol: 'K_p' }), // a symbol the server sends wins
        num('snake.current_m_s[0]', 'vx', 'Current Vx', 'm/s', 0),
      ],
    },
    {
      name: 'rov', title: 'ROV (6-DOF)', default_metric: 'rise',
      fields: [
        { path: 'thrust.tau', key: 'rov-tau', label: 'Thrust τ', unit: 'N, N, N, N·m, N·m, N·m', type: 'vector', form: true, default: [2000, 0, 0, 0, 0, 0],
          parts: ['τ₁ surge force X', 'τ₂ sway force Y', 'τ₃ heave force Z', 'τ₄ roll moment K', 'τ₅ pitch moment M', 'τ₆ yaw moment N']
            .map((label, i) => ({ label, unit: i < 3 ? 'N' : 'N·m' })) },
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
