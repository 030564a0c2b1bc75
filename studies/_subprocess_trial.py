"""Child interpreter for trials: pickled specs on stdin, the pickled outcome records on stdout.

Used by the Dask executor when a timeout is set (the parent kills this process when a trial overruns). With
``--loop`` the child serves trial after trial: each spec and each record is framed by an 8-byte little-endian
length, and the child exits at the end of its input (its parent closed the pipe or died). Without it, one spec
is read up to the end of the input and one record written. Anything the trials themselves write to stdout is
sent to stderr so that it cannot corrupt the records.
"""

from __future__ import annotations

import os
import pickle
import struct
import sys

HEADER = struct.Struct("<Q")


def _read_exact(stream, n):
    buf = bytearray()
    while len(buf) < n:
        chunk = stream.read(n - len(buf))
        if not chunk:
            return None
        buf += chunk
    return bytes(buf)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    inp = sys.stdin.buffer
    out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    from meshlines.studies.trial import execute_trial

    if "--loop" not in argv:
        spec = pickle.load(inp)
        pickle.dump(execute_trial(spec), out)
        out.flush()
        return
    while True:
        head = _read_exact(inp, HEADER.size)
        if head is None:
            return
        payload = _read_exact(inp, HEADER.unpack(head)[0])
        if payload is None:
            return
        record = pickle.dumps(execute_trial(pickle.loads(payload)))
        out.write(HEADER.pack(len(record)) + record)
        out.flush()


if __name__ == "__main__":
    main()
