namespace vqgrasp { int placeholder_kin() { return 0; } }
