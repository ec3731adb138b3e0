// Proof that the UBSan exclusion for CAF's headers (ubsan_ignorelist.txt) hides nothing of
// Meander's: a translation unit that includes CAF and spawns an actor (which trips CAF's own
// null check without the exclusion) must still report a null reference and a bad downcast in
// its own code. Built and run (as tests that must report) only in MEANDER_SANITIZE builds with
// UBSan; argv[1] picks the fault.
#include <caf/all.hpp>

#include <cstring>

namespace {
struct Base {
  virtual ~Base() = default;
};
struct Derived : Base {
  int x = 1;
};
struct Other : Base {
  int y = 2;
};

int through_null(int* p) {
  int& r = *p;  // UBSan null: reference binding to null pointer
  return r;
}
int downcast(Base* b) { return static_cast<Derived*>(b)->x; }  // UBSan vptr
}  // namespace

int main(int argc, char** argv) {
  caf::actor_system_config cfg;
  caf::actor_system sys{cfg};
  auto a = sys.spawn([]() -> caf::behavior { return {[](int x) { return x; }}; });
  caf::anon_send_exit(a, caf::exit_reason::user_shutdown);
  if (argc < 2) return 0;  // CAF alone: clean
  Other o;
  int* volatile none = nullptr;
  if (std::strcmp(argv[1], "null") == 0) return through_null(none);
  return downcast(&o);
}
