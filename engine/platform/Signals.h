// Ending a run on SIGINT or SIGTERM, cooperatively and within a bounded time.
//
// install_quit_handlers() makes the first SIGINT or SIGTERM set a flag that long loops poll
// (quit_requested()) so they can stop between frames and close their files; it also arms a one-shot
// alarm: a run that has not exited `grace_s` seconds after the signal (stuck in start-up, a parse, a
// shader compile, a driver call, a slow teardown) ends there, with the signal's own status. Every file the
// tools write is renamed into place complete or appended a whole line at a time (platform/File.h), so
// either way the files written so far are intact. A second signal ends the run at once.
#pragma once

namespace shroud::platform {

void install_quit_handlers(unsigned grace_s = 1);
// For a forked child before it runs another program: default actions and no pending alarm (an alarm
// survives exec and would end the program a second later).
void reset_quit_handlers_in_child();
bool quit_requested();
// The signal that asked to quit (SIGINT or SIGTERM), 0 when none did.
int quit_signal();
// The exit status a run that stopped for a signal returns: 128 + the signal, as a shell reports it.
inline int quit_status() {
    return 128 + quit_signal();
}

} // namespace shroud::platform
