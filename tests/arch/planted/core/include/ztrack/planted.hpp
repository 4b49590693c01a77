// A planted violation (tests/arch): a core header with an OS header and a hal/ header.
#pragma once
#include <cstdint>
#include <unistd.h>
#include "ztrack/hal/can_bus.hpp"
