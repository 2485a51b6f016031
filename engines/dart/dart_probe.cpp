// walkbench — what the DART tests do to DART itself (dart_probe.h):
// compiled into the DART tests only, never into the engine library.
#include "dart_probe.h"

#include <dart/constraint/ContactConstraint.hpp>

extern "C" void wb_dart_set_global_erp(double erp)
{
    dart::constraint::ContactConstraint::setErrorReductionParameter(erp);
}
