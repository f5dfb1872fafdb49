#pragma once

// The enclave a process's nodes use when their NodeOptions name none: what its command line
// set (Parameters sets it from --enclave / -p enclave:=), as rcl keeps it in its context. In
// the base library: Parameters knows no DDS and no OpenSSL.
#include <string>

namespace qavatar_msgs::security {

void set_process_enclave(const std::string& enclave);
std::string process_enclave();  // empty: none set

}  // namespace qavatar_msgs::security
