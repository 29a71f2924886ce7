#include "transcriptions/transcription_registry.h"

namespace lobatto {

Registry<TranscriptionFactory>& transcription_registry() {
  static Registry<TranscriptionFactory> r;
  return r;
}

std::unique_ptr<Transcription> make_transcription(const std::string& name) {
  return transcription_registry().get("transcription", name).factory();
}

}  // namespace lobatto
