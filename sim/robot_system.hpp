#pragma once
// What the run driver sees of a robot: an OdeSystem whose quadratures follow one layout, with
// the outputs needed for stop rules, samples and the energy audit.

#include <Eigen/Dense>

#include "sim/ode_system.hpp"
#include "sim/run_result.hpp"
#include "sim/run_spec.hpp"

namespace eelab {

// Quadrature layout shared by every robot (indices into q).
enum Quadrature : int {
  kEnergy = 0,     // ∫ P dt, P = actuator power [J]
  kEnergyAbs = 1,  // ∫ |P| dt
  kEnergyPos = 2,  // ∫ max(P, 0) dt
  kFluid = 3,      // robot-specific energy lost to the fluid (see audit())
  kPath = 4,       // path length of the CM / vehicle origin [m]
  kBreakdown = 5,  // ∫ P_i dt per joint or DOF
};

class RobotSystem : public OdeSystem {
 public:
  virtual void initial_state(double* x) const = 0;
  virtual double mass_kg() const = 0;
  virtual int breakdown_size() const = 0;
  virtual Eigen::Vector3d position(const double* x) const = 0;  // m; snake (px, py, 0), ROV NED
  virtual Eigen::Vector3d attitude(const double* x) const = 0;  // roll, pitch, yaw [rad]
  virtual double speed(const double* x) const = 0;              // |velocity| [m/s]
  virtual double forward_speed(const double* x) const = 0;      // snake v̄_t, ROV surge u [m/s]
  virtual double power(double t, const double* x) = 0;          // actuator power [W]
  virtual double cycle_period_s() const { return 0.0; }         // 0: no gait cycle
  // Changes the drive from sim time t (see InputEvent); the driver then restarts the integrator.
  virtual void apply(double t, const InputEvent& event) = 0;
  // Energy balance between states x0 and x1 with quadratures q1 (q0 = 0).
  virtual EnergyAudit audit(const double* x0, const double* x1, const double* q1) = 0;
};

}  // namespace eelab
