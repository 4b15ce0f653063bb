// rockcut: the laboratory scenes "ucs" and "brazilian": a calibrated material's
// specimen loaded by two platens.
#pragma once

namespace rockcut {

// Registers the "ucs" and "brazilian" scene types.
void register_lab_scenes();

}  // namespace rockcut
