#include "math/interrupts.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace crossray {

namespace {

// A fixed table the handler can read without allocating or locking (only async-signal-safe
// calls in the handler: unlink, signal, _exit).
constexpr int kSlots = 64;
constexpr std::size_t kLongestPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kLongestPath];
};
Slot slots[kSlots];

extern "C" void onInterrupt(int signal) {
  for (Slot& slot : slots) {
    if (slot.state.load(std::memory_order_acquire) == kReady) ::unlink(slot.path);
  }
  _exit(128 + signal);
}

}  // namespace

void installInterruptHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, signal);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
  // A parent may hand us these signals blocked (the mask is inherited through exec), which
  // would hold a Ctrl-C until the render ends; the threads started later inherit this mask.
  sigset_t ours;
  sigemptyset(&ours);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&ours, signal);
  pthread_sigmask(SIG_UNBLOCK, &ours, nullptr);
}

int registerTemporaryFile(const char* path) {
  if (std::strlen(path) >= kLongestPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) {
      std::strcpy(slots[i].path, path);
      slots[i].state.store(kReady, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void releaseTemporaryFile(int slot) {
  if (slot >= 0 && slot < kSlots) slots[slot].state.store(kFree, std::memory_order_release);
}

}  // namespace crossray
