#include "sim/cvodes_integrator.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace eelab {
namespace {

class CvodesIntegrator final : public Integrator {
 public:
  CvodesIntegrator(OdeSystem& system, const SolverSettings& settings) : sys_(system), settings_(settings) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    n_ = sys_.state_size();
    nq_ = sys_.quadrature_size();
    y_ = N_VNew_Serial(n_, ctx_);
    dky_ = N_VNew_Serial(n_, ctx_);
    if (nq_ > 0) {
      q_ = N_VNew_Serial(nq_, ctx_);
      dkq_ = N_VNew_Serial(nq_, ctx_);
    }
  }
  ~CvodesIntegrator() override {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (A_) SUNMatDestroy(A_);
    for (N_Vector v : {y_, dky_, q_, dkq_})
      if (v) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }

  void reset(double t0, const double* x0, const double* q0) override {
    std::copy(x0, x0 + n_, N_VGetArrayPointer(y_));
    if (nq_ > 0) std::copy(q0, q0 + nq_, N_VGetArrayPointer(q_));
    if (mem_) CVodeFree(&mem_);
    const bool bdf = settings_.method == SolverMethod::bdf;
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx_);
    if (!mem_) throw std::runtime_error("CVodeCreate failed");
    check(CVodeInit(mem_, &CvodesIntegrator::f, t0, y_), "CVodeInit");
    check(CVodeSetErrHandlerFn(mem_, &CvodesIntegrator::on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, settings_.rtol, settings_.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem_, settings_.max_steps), "CVodeSetMaxNumSteps");
    if (settings_.max_step_s > 0) check(CVodeSetMaxStep(mem_, settings_.max_step_s), "CVodeSetMaxStep");
    if (bdf) {
      if (!A_) A_ = SUNDenseMatrix(n_, n_, ctx_);
      if (!ls_) ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
    } else {
      if (nls_) SUNNonlinSolFree(nls_);
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
    if (nq_ > 0) {
      check(CVodeQuadInit(mem_, &CvodesIntegrator::fq, q_), "CVodeQuadInit");
      check(CVodeQuadSStolerances(mem_, settings_.rtol, settings_.atol), "CVodeQuadSStolerances");
      check(CVodeSetQuadErrCon(mem_, SUNTRUE), "CVodeSetQuadErrCon");
    }
    t_ = t_prev_ = t0;
    t_stop_ = -1.0;
    error_.clear();
  }

  bool step(double t_stop) override {
    if (t_stop <= t_) return false;
    // CVodeSetMaxNumSteps only limits the steps taken within one CVode call, and every call here
    // takes a single step (CV_ONE_STEP), so the run's step budget is enforced here (before this
    // check, max_steps had no effect on bdf/adams runs).
    long steps_taken = 0;
    CVodeGetNumSteps(mem_, &steps_taken);
    if (steps_taken >= settings_.max_steps) {
      error_ = "CVODES: maximum number of steps reached";
      return false;
    }
    if (t_stop != t_stop_) {
      CVodeSetStopTime(mem_, t_stop);
      t_stop_ = t_stop;
    }
    double tret = t_;
    const int flag = CVode(mem_, t_stop, y_, &tret, CV_ONE_STEP);
    if (flag < 0) {
      if (error_.empty()) error_ = std::string("CVODES failed: ") + CVodeGetReturnFlagName(flag);
      return false;
    }
    if (!(tret > t_)) {
      // The step made no progress (t + h = t). This happens when the right-hand side keeps failing
      // beyond some t: CVODES retries with smaller steps, creeps towards that t and then takes
      // zero-length steps forever (only max_steps ended it, after 20 million steps).
      error_ = "CVODES: no progress at t = " + std::to_string(t_) +
               " s (step size below the resolution of t; the right-hand side keeps failing?)";
      return false;
    }
    double h = 0.0;
    CVodeGetLastStep(mem_, &h);
    t_prev_ = tret - h;
    t_ = tret;
    return true;
  }

  double t() const override { return t_; }
  double t_prev() const override { return t_prev_; }

  void interpolate(double t, double* x, double* q) override {
    t = std::clamp(t, t_prev_, t_);
    // Before the first step CVODES has no step size yet (h = 0), and CVodeGetDky returns NaN
    // (it scales by (t − tn)/h); the first output sample at t0 was NaN. The only admissible t is
    // t0, whose values are still in y_ and q_ (CVode has not written to them yet).
    long steps_taken = 0;
    CVodeGetNumSteps(mem_, &steps_taken);
    if (steps_taken == 0) {
      std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, x);
      if (nq_ > 0) std::copy(N_VGetArrayPointer(q_), N_VGetArrayPointer(q_) + nq_, q);
      return;
    }
    CVodeGetDky(mem_, t, 0, dky_);
    std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
    if (nq_ > 0) {
      CVodeGetQuadDky(mem_, t, 0, dkq_);
      std::copy(N_VGetArrayPointer(dkq_), N_VGetArrayPointer(dkq_) + nq_, q);
    }
  }

  SolverStats stats() const override {
    SolverStats s;
    long v = 0;
    CVodeGetNumSteps(mem_, &v);
    s.steps = v;
    CVodeGetNumRhsEvals(mem_, &v);
    s.rhs_evals = v;
    if (settings_.method == SolverMethod::bdf) {
      CVodeGetNumLinRhsEvals(mem_, &v);
      s.rhs_evals += v;
      CVodeGetNumJacEvals(mem_, &v);
      s.jacobian_evals = v;
    }
    CVodeGetNumErrTestFails(mem_, &v);
    s.failed_steps = v;
    return s;
  }

  const std::string& error() const override { return error_; }

 private:
  static int f(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodesIntegrator*>(user);
    return self->sys_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
  }
  static int fq(sunrealtype t, N_Vector y, N_Vector qdot, void* user) {
    auto* self = static_cast<CvodesIntegrator*>(user);
    return self->sys_.quadrature_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(qdot)) ? 0 : 1;
  }
  static void on_error(int code, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<CvodesIntegrator*>(user);
    if (code < 0) self->error_ = std::string(module) + "/" + function + ": " + msg;
  }
  static void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(std::string(what) + " failed");
  }

  OdeSystem& sys_;
  SolverSettings settings_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, dky_ = nullptr, q_ = nullptr, dkq_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  int n_ = 0, nq_ = 0;
  double t_ = 0.0, t_prev_ = 0.0, t_stop_ = -1.0;
  std::string error_;
};

}  // namespace

std::unique_ptr<Integrator> make_cvodes_integrator(OdeSystem& system, const SolverSettings& settings) {
  return std::make_unique<CvodesIntegrator>(system, settings);
}

}  // namespace eelab
