/* libmrs_bind.so: make the roscpp processes of a mission listen on one address only.
 *
 * ROS 1 has no authentication, so a mission's only protection is where its processes
 * listen. rospy and rosmaster bind ROS_IP, and roscpp binds its TCPROS server to
 * loopback when ROS_IP is a loopback address, but roscpp's XML-RPC server (xmlrpcpp's
 * XmlRpcSocket::bind) always binds INADDR_ANY, whatever ROS_IP says: the XML-RPC servers
 * of `rosbag record` and `rosout` accept calls (`shutdown`, ...) from any host.
 *
 * With LD_PRELOAD naming this library and MRS_BIND_ADDRESS set to an IPv4 address, every
 * bind() to INADDR_ANY binds that address instead (and one to in6addr_any binds ::1 when
 * the address is a loopback one). Every other bind() is left alone, and without
 * MRS_BIND_ADDRESS the library changes nothing. The mission runner sets both variables
 * for every process it starts (docs/missions.md, "Missions": binding).
 */
#define _GNU_SOURCE
#include <arpa/inet.h>
#include <dlfcn.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

typedef int (*bind_fn)(int, const struct sockaddr *, socklen_t);

int bind(int fd, const struct sockaddr *addr, socklen_t len)
{
  static bind_fn real_bind = NULL;
  if (real_bind == NULL) {
    real_bind = (bind_fn)dlsym(RTLD_NEXT, "bind");
    if (real_bind == NULL) {
      errno = ENOSYS;
      return -1;
    }
  }
  const char *want = getenv("MRS_BIND_ADDRESS");
  struct in_addr target;
  if (want == NULL || addr == NULL || inet_pton(AF_INET, want, &target) != 1)
    return real_bind(fd, addr, len);
  if (addr->sa_family == AF_INET && len >= (socklen_t)sizeof(struct sockaddr_in)) {
    struct sockaddr_in copy;
    memcpy(&copy, addr, sizeof copy);
    if (copy.sin_addr.s_addr == htonl(INADDR_ANY)) {
      copy.sin_addr = target;
      return real_bind(fd, (const struct sockaddr *)&copy, sizeof copy);
    }
  } else if (addr->sa_family == AF_INET6 && len >= (socklen_t)sizeof(struct sockaddr_in6)) {
    struct sockaddr_in6 copy6;
    memcpy(&copy6, addr, sizeof copy6);
    if (memcmp(&copy6.sin6_addr, &in6addr_any, sizeof in6addr_any) == 0 &&
        (ntohl(target.s_addr) >> 24) == 127) {
      copy6.sin6_addr = in6addr_loopback;
      return real_bind(fd, (const struct sockaddr *)&copy6, sizeof copy6);
    }
  }
  return real_bind(fd, addr, len);
}
