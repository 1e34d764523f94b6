// libFuzzer target: ALM's own model format (Model::load).
#include "fuzz_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  fuzz_model_file(data, size, alm::lwpr::Model::Format::alm);
  return 0;
}
