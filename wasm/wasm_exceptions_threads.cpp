// The threads build's half of WebAssembly exception handling (libunwind's Unwind-wasm.c, which
// this replaces): the channel between the code clang generates in catch blocks and the C++
// personality function. Only the build with pthreads links this file.
//
// Why: Emscripten 3.1.6's prebuilt libunwind-mt-except defines __wasm_lpad_context as a
// thread_local, but Debian's clang-14 writes it from catch blocks as an ordinary global. The two
// then use different addresses, the personality never sees the landing pad, and every typed
// catch (catch (const std::exception&)) misses: each error reaches JavaScript as a bare
// WebAssembly.Exception instead of its message. Defining the channel here, as the ordinary
// global clang expects, keeps libunwind's object out of the link.
//
// The channel is then shared by all threads, as clang-14's code makes it anyway: a typed catch
// is dispatched in the few instructions between the generated stores and the personality's
// reads. The kernels' helper threads catch only with catch (...), which never reaches here, so
// typed catches run on the calling thread only.
#include <cstdint>

extern "C" {

struct _Unwind_Exception {
  uint64_t exception_class;
  void (*exception_cleanup)(int reason, _Unwind_Exception* exception);
};

// Written by the generated catch code before _Unwind_CallPersonality; read back as `selector`.
struct _Unwind_LandingPadContext {
  uintptr_t lpad_index;
  uintptr_t lsda;
  uintptr_t selector;
};

int __gxx_personality_wasm0(int version, int actions, uint64_t exception_class,
                            _Unwind_Exception* exception, _Unwind_LandingPadContext* context);

_Unwind_LandingPadContext __wasm_lpad_context;

int _Unwind_CallPersonality(void* exception) {
  auto* e = static_cast<_Unwind_Exception*>(exception);
  __wasm_lpad_context.selector = 0;
  // Version 1, _UA_CLEANUP_PHASE: wasm has one phase, as the prebuilt libc++abi expects.
  return __gxx_personality_wasm0(1, 2, e->exception_class, e, &__wasm_lpad_context);
}

int _Unwind_RaiseException(_Unwind_Exception* e) {
  __builtin_wasm_throw(0, e);  // tag 0: C++ exceptions
}

void _Unwind_DeleteException(_Unwind_Exception* e) {
  const int foreign_exception_caught = 6;  // _URC_FOREIGN_EXCEPTION_CAUGHT
  if (e->exception_cleanup) e->exception_cleanup(foreign_exception_caught, e);
}

void _Unwind_SetGR(_Unwind_LandingPadContext* context, int index, uintptr_t value) {
  if (index == 1) context->selector = value;
}

uintptr_t _Unwind_GetIP(_Unwind_LandingPadContext* context) {
  return context->lpad_index + 2;  // the personality takes it as a 1-based index after -1
}

void _Unwind_SetIP(_Unwind_LandingPadContext*, uintptr_t) {}

uintptr_t _Unwind_GetLanguageSpecificData(_Unwind_LandingPadContext* context) {
  return context->lsda;
}

uintptr_t _Unwind_GetRegionStart(_Unwind_LandingPadContext*) {
  return 0;
}

}  // extern "C"
