// A planted sim/ header (tests/arch).
#pragma once
