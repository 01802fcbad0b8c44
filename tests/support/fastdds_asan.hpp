#pragma once
// Include once, in the one file of a test executable that creates DDS writers.
//
// Fast DDS 2.9.1 (Debian's libfastrtps2.9) deletes an 88-byte object through a 56-byte static
// type in RTPSWriter::~RTPSWriter, so every DataWriter deletion trips ASan's
// new-delete-type-mismatch check. That is in the library, not in dodge: switch only that check
// off (ASAN_OPTIONS from the environment still applies on top).
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
