// Progress and warnings of long library calls (captive batches, OpenFOAM runs, the pipeline).
// Libraries print nothing themselves: they hand each message to the caller's handler, which
// the command line prints (progress on one updated stderr line, information on stdout,
// warnings on stderr) and Python can show as a progress bar or log.
#pragma once

#include <functional>
#include <string>
#include <utility>

namespace manta {

enum class MessageLevel {
  Progress,  ///< a step of a long loop: `done` of `total` (the text says which)
  Info,      ///< a result or a stage of the work (the command line's standard output)
  Warning,   ///< something the user should know: a failed run, an unconverged case
};

struct Message {
  MessageLevel level = MessageLevel::Info;
  std::string text;         ///< one or more lines; Info text carries its own line ends
  int done = 0, total = 0;  ///< for Progress
};

/// The caller's handler; an empty one drops every message.
using MessageHandler = std::function<void(const Message&)>;

inline void notify(const MessageHandler& handler, MessageLevel level, std::string text, int done = 0, int total = 0) {
  if (handler) handler(Message{level, std::move(text), done, total});
}

}  // namespace manta
