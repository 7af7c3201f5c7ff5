#pragma once
// Ctrl-C and SIGTERM for the commands that run simulations (run, sweep): the handler only records
// the signal; the loops look at it between steps, finish the step they are in and write what they
// have with "status": "interrupted" (exit 130). A second signal ends the process at once.

namespace cohort::cli {

void install_interrupt_handlers();
// The signal that arrived (SIGINT, SIGTERM), 0 while none has.
int interrupt_signal();
// "SIGINT", "SIGTERM" (for summary.json's reason), "" while none has arrived.
const char* interrupt_name();

inline constexpr int kInterruptedExit = 130;

}  // namespace cohort::cli
