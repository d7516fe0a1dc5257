// Ipopt's clock, for the nmpc-sim executable only (linked into it, never into
// the library: a program that links nmpc_sim keeps Ipopt's own clock).
//
// Ipopt 3.11 (Debian 12's coinor-libipopt) times every task it runs
// (TimedTask::Start/End, always on: 3.11 has no option to switch its timing
// statistics off) and reads the CPU clock through Ipopt::CpuTime() and
// Ipopt::SysTime(), each a getrusage system call: about 860 calls per solve
// of the shipped quadcopter (22,359 in the 26 solves of
// scenarios/quad_lemniscate_dt.yaml, counted with strace -c). The definitions below take precedence
// over libipopt's own (ELF symbol interposition: the executable exports them,
// and libipopt calls them through its PLT) and read the monotonic clock
// instead, which costs no system call (vDSO).
//
// Consequences in this executable: Ipopt's timing statistics (print_level
// >= 5 "CPU secs") count elapsed time rather than process CPU time, and
// SysTime reports 0. The per-solve limits max_cpu_time and max_solve_time do
// not depend on it: IpoptSolver measures them with its own clocks. With a
// libipopt linked -Bsymbolic the library's own definitions would be used and
// nothing changes. Configure with -DNMPC_SIM_APP_IPOPT_CLOCK=OFF to leave
// this file out (bench/ipopt_clock_ab.py compares the two).

#include <chrono>

#include <IpUtils.hpp>

namespace Ipopt {

Number CpuTime() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Number SysTime() { return 0.0; }

}  // namespace Ipopt
