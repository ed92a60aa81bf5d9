#include "sim/cvodes_integrator.hpp"

#include "sim/cvodes_dense_lu.hpp"
#include "sim/dense_lu.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace eelab {

// ---- the dense LU linear solver (sim/cvodes_dense_lu.hpp) ----
namespace {

struct DenseLuContent {
  sunindextype n = 0;
  std::vector<sunindextype> piv;
  sunindextype last_flag = 0;
};

DenseLuContent* dense_lu(SUNLinearSolver S) { return static_cast<DenseLuContent*>(S->content); }

}  // namespace

SUNLinearSolver make_dense_lu_solver(SUNContext ctx, sunindextype n) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw std::runtime_error("SUNLinSolNewEmpty failed");
  auto* c = new DenseLuContent;
  c->n = n;
  c->piv.resize(static_cast<std::size_t>(n));
  S->content = c;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver S) {
    dense_lu(S)->last_flag = 0;
    return SUNLS_SUCCESS;
  };
  S->ops->setup = [](SUNLinearSolver S, SUNMatrix A) {
    DenseLuContent* c = dense_lu(S);
    if (SUNDenseMatrix_Rows(A) != c->n || SUNDenseMatrix_Columns(A) != c->n) {
      c->last_flag = SUNLS_ILL_INPUT;
      return SUNLS_ILL_INPUT;
    }
    c->last_flag = dense_lu_factor(SUNDenseMatrix_Data(A), c->n, c->piv.data());
    return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
  };
  S->ops->solve = [](SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
    DenseLuContent* c = dense_lu(S);
    double* xd = N_VGetArrayPointer(x);
    const double* bd = N_VGetArrayPointer(b);
    if (xd != bd) std::copy(bd, bd + c->n, xd);
    dense_lu_solve(SUNDenseMatrix_Data(A), c->n, c->piv.data(), xd);
    c->last_flag = 0;
    return SUNLS_SUCCESS;
  };
  S->ops->lastflag = [](SUNLinearSolver S) { return dense_lu(S)->last_flag; };
  S->ops->free = [](SUNLinearSolver S) {
    if (!S) return SUNLS_SUCCESS;
    delete dense_lu(S);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  };
  return S;
}

namespace {

constexpr double kNewtonConvCoef = 0.03;  // CVodeSetNonlinConvCoef for bdf (CVODES default 0.1)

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
    // The fused vector operations (N_VLinearCombination, N_VScaleAddMulti): without them CVODES
    // falls back to one N_VLinearSum per Nordsieck column in the predictor, the corrector update
    // and CVodeGetDky (issue 14; docs/benchmarks.md). CVODES clones its vectors from y_ and q_,
    // so they all get them.
    for (N_Vector v : {y_, dky_, q_, dkq_})
      if (v && N_VEnableFusedOps_Serial(v, SUNTRUE) != 0) throw std::runtime_error("N_VEnableFusedOps_Serial failed");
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
      if (!ls_) ls_ = make_dense_lu_solver(ctx_, n_);  // SUNLinSol_Dense's algorithm, vectorised
      check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      // The Newton iteration converged to 0.03 of the local error test instead of CVODES's 0.1:
      // the error estimates are cleaner, fewer steps fail the error test, and the runs take fewer
      // steps for a few more Newton iterations (issue 14: n = 5 / 10 / 20 snake at 1e-8: steps
      // −11 / −7 / −2 %, energy against a 1e-10 run as close or closer; docs/benchmarks.md).
      check(CVodeSetNonlinConvCoef(mem_, kNewtonConvCoef), "CVodeSetNonlinConvCoef");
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
      if (nq_ > 0 && q) std::copy(N_VGetArrayPointer(q_), N_VGetArrayPointer(q_) + nq_, q);
      return;
    }
    if (t == t_) {
      // The end of the last step: CVode returned y(t_) in y_ (what CVodeGetDky would compute).
      std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, x);
    } else {
      CVodeGetDky(mem_, t, 0, dky_);
      std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
    }
    if (nq_ > 0 && q) {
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
