/* nms.mpi: the few MPI primitives the "mpi" backend of nms.parallel.map needs
 * (scripts/nms/run/mpi_map.lua builds the protocol on them). MPI is optional at
 * build time: without it (no NMS_HAVE_MPI) the table holds available = false
 * and every other function raises "this nms was built without MPI".
 *
 * Lua API (table pushed by nms_open_mpi, installed by the host as nms.mpi):
 *
 *   available                 true when built with MPI
 *   rank, size = init{quiet = true}
 *       MPI_Init once (later calls return the same numbers). quiet: on ranks
 *       > 0 stdout is redirected to /dev/null so a script's prints appear
 *       once. Registers an exit handler: rank 0 sends the END tag (0-byte
 *       message) to every rank not marked lost, then every rank finalizes; a
 *       rank > 0 that reaches its exit first waits for END before finalizing.
 *   send(dest, tag, bytes)    non-blocking send of a string (the buffer is
 *                             kept until the send completes; tags 1..30000)
 *   src, tag, bytes = recv(timeout_s)
 *       the next message from any rank; nil after timeout_s (< 0: wait for
 *       ever). Waits by probing with a growing sleep (50 us to 2 ms), never by
 *       spinning: ranks share cores with the evaluations. A message with the
 *       END tag on a rank > 0 finalizes and exits the process (status 0)
 *       without returning.
 *   mark_lost(rank)           rank was given up: the exit handler sends no END
 *                             to it, and no rank calls MPI_Finalize (which in
 *                             OpenMPI 4 waits for the dead one for ever)
 *   ok, bytes = eval(fn, arg, timeout_s, beat_dest, beat_tag, beat_bytes, beat_s)
 *       fn(arg) in a forked child (like nms.parallel.map, one item): fn must
 *       return a string, which comes back as bytes. While the child runs the
 *       parent sends beat_bytes to beat_dest with beat_tag every beat_s
 *       seconds (a heartbeat; beat_dest < 0: none). On failure ok = false and
 *       bytes is the reason in nms.parallel.map's words: "timeout after T s",
 *       "crashed: signal N", "exited with status N", "exited without a
 *       result", or the Lua error message with a traceback.
 *   t = idle_s()              seconds this process has slept inside recv
 *                             waiting for a message (wall time minus this is
 *                             what the rank itself costs: on rank 0, the
 *                             master's cost) */
#ifndef NMS_LUA_MPI_H
#define NMS_LUA_MPI_H

#include <lua.h>

/* the tag that ends a rank > 0 (see recv) */
#define NMS_MPI_TAG_END 9

/* Pushes the nms.mpi table; returns 1. */
int nms_open_mpi(lua_State *L);

#endif
