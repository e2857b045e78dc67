#pragma once
// The seven plugin slots of the pipeline (DESIGN.md).
#include "kestrel/slots/control.hpp"
#include "kestrel/slots/estimation.hpp"
#include "kestrel/slots/hardware.hpp"
#include "kestrel/slots/mapping.hpp"
#include "kestrel/slots/odometry.hpp"
#include "kestrel/slots/planning.hpp"
#include "kestrel/slots/tracking.hpp"
