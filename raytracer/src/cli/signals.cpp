#include "cli/signals.h"

#include <csignal>
#include <initializer_list>

namespace snowfx::cli {

namespace {
std::atomic<bool> g_cancel{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
    if (g_signal == 0) g_signal = sig;
    g_cancel.store(true);
}
}  // namespace

const std::atomic<bool>& install_cancel_handlers() {
    static bool installed = false;
    if (!installed) {
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaction(s, &sa, nullptr);
        installed = true;
    }
    return g_cancel;
}

int cancel_signal() { return g_signal; }

}  // namespace snowfx::cli
