namespace vqgrasp { int placeholder_core() { return 0; } }
