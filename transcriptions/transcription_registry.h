// The transcriptions by name (--transcription): each registers itself from its own file with
// LOBATTO_REGISTER_TRANSCRIPTION.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "framework/named_registry.h"
#include "transcriptions/transcription.h"

namespace lobatto {

using TranscriptionFactory = std::function<std::unique_ptr<Transcription>()>;
Registry<TranscriptionFactory>& transcription_registry();
// Throws InputError naming the registered transcriptions.
std::unique_ptr<Transcription> make_transcription(const std::string& name);

}  // namespace lobatto

#define LOBATTO_REGISTER_TRANSCRIPTION(name, description, factory)     \
  static const bool LOBATTO_CONCAT(lobatto_transcription_, __LINE__) = \
      ::lobatto::transcription_registry().add(name, description, factory)
