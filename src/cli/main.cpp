// pneumarm: the command-line program. A thin layer: it parses flags, calls the
// library and prints; bad input ends with one message on stderr and exit code 2.

#include <iostream>
#include <new>

#include "commands.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

int main(int argc, char** argv) {
  CLI::App app;
  pneumarm::cli::Runner run;
  pneumarm::cli::BuildApp(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return pneumarm::kInputErrorExitCode;
  }

  try {
    return run ? run() : 0;
  } catch (const pneumarm::config::Interrupted& e) {
    // the staging objects removed the temporary outputs while the stack unwound
    std::cerr << "pneumarm: " << e.what() << "; nothing was written\n";
    return e.exit_code();
  } catch (const pneumarm::InputError& e) {
    std::cerr << "pneumarm: error: " << e.what() << "\n";
    return pneumarm::kInputErrorExitCode;
  } catch (const pneumarm::sim::MujocoError& e) {
    // MuJoCo refusing a validated model mid-run follows from the model (its <size>
    // limits), as a diverging simulation does: bad input
    std::cerr << "pneumarm: error: " << e.what() << "\n";
    return pneumarm::kInputErrorExitCode;
  } catch (const std::bad_alloc&) {
    std::cerr << "pneumarm: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pneumarm: internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "pneumarm: internal error: unknown exception\n";
    return 1;
  }
}
