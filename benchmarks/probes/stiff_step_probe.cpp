// What bounds CVODE BDF's step on the compressible IC-3 run of benchmarks/compressible.py
// (10 s, 0.3 g lane change + out-of-phase 0.02 m bump at 1 s): CVODE in one-step mode, and
// after every step the component whose weighted estimated local error |ele_i| w_i is largest
// (CVodeGetEstLocalErrors, CVodeGetErrWeights), the step, the order, the Newton iterations
// and Jacobian evaluations so far. One CSV line per step on stdout; read by
// benchmarks/stiff_step_probe.py (docs/performance.md, "What bounds the stiff step").
//   stiff_step_probe [rtol] [orifice_transition_pressure_Pa (0 = the preset's)] [t_end] [max_order] [stald 0/1]
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "hydrolink/inputs/half_sine.hpp"
#include "hydrolink/inputs/lane_change.hpp"
#include "hydrolink/runs/vehicle_system.hpp"
#include "hydrolink/vehicles/presets.hpp"

using namespace hydrolink;

namespace {
int rhs(double t, N_Vector y, N_Vector yd, void* u) {
  return static_cast<VehicleSystem*>(u)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
}
int jac(double t, N_Vector y, N_Vector, SUNMatrix j, void* u, N_Vector, N_Vector, N_Vector) {
  return static_cast<VehicleSystem*>(u)->jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(j));
}
}  // namespace

int main(int argc, char** argv) {
  const double rtol = argc > 1 ? std::atof(argv[1]) : 1e-8;
  const double dpt = argc > 2 ? std::atof(argv[2]) : 0.0;
  const double t_end = argc > 3 ? std::atof(argv[3]) : 10.0;
  const int max_order = argc > 4 ? std::atoi(argv[4]) : 5;
  const bool stald = argc > 5 && std::atoi(argv[5]) != 0;
  Design d = preset("IC-3");
  if (dpt > 0.0) d.compressible.orifice_transition_pressure = dpt;
  const VehicleModel model(build_params(d));
  Excitation ex;
  ex.roads.fill(std::make_shared<HalfSineRoad>(0.02, 0.2, 1.0, PerSide{1.0, -1.0}));
  ex.lateral = std::make_shared<LaneChangeLateral>(0.3 * 9.80665, 0.3, 1.0, 0.0);
  SolverOptions o;
  o.rtol = rtol;
  o.method = Method::kBdf;
  const SolverOptions opt = run_options(model, ex, o, Fidelity::kCompressible);
  VehicleSystem sys(model, ex, Fidelity::kCompressible);
  const int n = sys.size();
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx), ele = N_VNew_Serial(n, ctx), ewt = N_VNew_Serial(n, ctx);
  N_Vector atol = N_VNew_Serial(n, ctx);
  std::vector<double> y0 = model.rest_state(Fidelity::kCompressible), scale(n);
  sys.tolerance_scales(scale.data());
  for (int i = 0; i < n; ++i) {
    N_VGetArrayPointer(y)[i] = y0[i];
    N_VGetArrayPointer(atol)[i] = opt.atol * scale[i];
  }
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSetUserData(mem, &sys);
  CVodeSVtolerances(mem, rtol, atol);
  CVodeSetMaxStep(mem, opt.max_step);
  CVodeSetMaxNumSteps(mem, 1000000);
  CVodeSetMaxOrd(mem, max_order);
  CVodeSetStabLimDet(mem, stald ? SUNTRUE : SUNFALSE);
  SUNMatrix a = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, a, ctx);
  CVodeSetLinearSolver(mem, ls, a);
  CVodeSetJacFn(mem, jac);
  std::vector<double> kinks = ex.kinks();
  kinks.push_back(t_end);
  std::printf("t,h,order,argmax,share,nni,nje,ncfn,netf,nsetups\n");
  double t = 0.0;
  for (double stop : kinks) {
    if (stop <= t) continue;
    CVodeSetStopTime(mem, stop);
    while (t < stop) {
      const int f = CVode(mem, stop, y, &t, CV_ONE_STEP);
      if (f < 0) {
        std::fprintf(stderr, "CVODE flag %d at t = %g\n", f, t);
        return 1;
      }
      CVodeGetEstLocalErrors(mem, ele);
      CVodeGetErrWeights(mem, ewt);
      double h = 0.0, total = 0.0, worst = -1.0;
      int q = 0, arg = 0;
      CVodeGetLastStep(mem, &h);
      CVodeGetLastOrder(mem, &q);
      for (int i = 0; i < n; ++i) {
        const double e = std::pow(N_VGetArrayPointer(ele)[i] * N_VGetArrayPointer(ewt)[i], 2);
        total += e;
        if (e > worst) worst = e, arg = i;
      }
      long nni, nje, ncfn, netf, nsetups;
      CVodeGetNumNonlinSolvIters(mem, &nni);
      CVodeGetNumJacEvals(mem, &nje);
      CVodeGetNumNonlinSolvConvFails(mem, &ncfn);
      CVodeGetNumErrTestFails(mem, &netf);
      CVodeGetNumLinSolvSetups(mem, &nsetups);
      std::printf("%.9g,%.6g,%d,%d,%.4f,%ld,%ld,%ld,%ld,%ld\n", t, h, q, arg, total > 0 ? worst / total : 0.0, nni,
                  nje, ncfn, netf, nsetups);
    }
    if (stop < t_end) CVodeReInit(mem, t, y);
  }
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y); N_VDestroy(ele); N_VDestroy(ewt); N_VDestroy(atol);
  SUNContext_Free(&ctx);
  return 0;
}
