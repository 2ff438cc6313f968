#include <cello/scenes/resource_estimate.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace cello
{
  double
  current_rss_bytes ()
  {
    std::ifstream statm ("/proc/self/statm");
    double        size = 0, resident = 0;
    if (!(statm >> size >> resident))
      return 0;
    return resident * double (sysconf (_SC_PAGESIZE));
  }


  double
  peak_rss_bytes ()
  {
    rusage usage{};
    getrusage (RUSAGE_SELF, &usage);
    return double (usage.ru_maxrss) * 1024; // kB on Linux
  }


  double
  available_memory_bytes ()
  {
    std::ifstream meminfo ("/proc/meminfo");
    std::string   name, unit;
    double        value = 0;
    while (meminfo >> name >> value >> unit)
      if (name == "MemAvailable:")
        return value * 1024;
    return 0;
  }


  std::string
  describe_bytes (const double bytes)
  {
    char text[32];
    if (bytes >= 1e9)
      std::snprintf (text, sizeof (text), "%.3g GB", bytes / 1e9);
    else
      std::snprintf (text, sizeof (text), "%.3g MB", bytes / 1e6);
    return text;
  }
} // namespace cello
