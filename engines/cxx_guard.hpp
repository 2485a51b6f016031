// walkbench — the C++ adapters' one boundary (Bullet, Simbody, DART).
//
// No C++ exception crosses an adapter's C interface (engine.h): every hook
// of a C++ adapter runs its body through wb::guarded(), which turns any
// exception out of it -- the library's own (a SimTK::Exception, a DART or
// Bullet std::exception), or std::bad_alloc -- into WB_ERR_SOLVER with the
// library's message, "NAME: LIBRARY: what()".  Written once, here.
#ifndef WALKBENCH_CXX_GUARD_HPP
#define WALKBENCH_CXX_GUARD_HPP

#include <exception>

#include "walkbench/engine.h"
#include "walkbench/error.h"

namespace wb {

/// Runs body(), which returns a WB_* status; an exception out of it
/// becomes WB_ERR_SOLVER with "name: library: what()" in *err (nullable).
template <class Body> int guarded(const char *name, const char *library, wb_error *err, Body &&body) noexcept
{
    try {
        return body();
    } catch (const std::exception &e) {
        return wb_fail(err, WB_ERR_SOLVER, "%s: %s: %s", name, library, e.what());
    } catch (...) {
        return wb_fail(err, WB_ERR_SOLVER, "%s: %s: an unknown C++ exception", name, library);
    }
}

/// The fault hook (engine.h) of a C++ adapter whose content type E keeps
/// the call that is to fail as `int fault`, 1 + its wb_engine_call (0:
/// none): the adapter's hooks check it and make the library fail there.
template <class E> int record_fault(void *content, wb_engine_call call, wb_error *err) noexcept
{
    (void)err;
    static_cast<E *>(content)->fault = 1 + (int)call;
    return WB_OK;
}

} // namespace wb

#endif
