// SPDX-License-Identifier: Apache-2.0
#pragma once
// CPU time of this process (user + system), in seconds, from getrusage(RUSAGE_SELF).

namespace hk::common {

double cpu_seconds();

}  // namespace hk::common
