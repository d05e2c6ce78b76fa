"""The tools' atomic file writer, the Python twin of common/io/atomic_file:
the data goes to a temporary file beside the target, is fsynced and renamed
over it, so a reader never sees half a file and a failure leaves none."""
import os
import tempfile


def write_with(path, writer, make_dirs=False):
    """writer(tmp_path) writes the whole file under tmp_path (for libraries
    that write by file name: savefig, an LCM log); then it replaces path.
    A missing directory is an error (OSError) unless make_dirs."""
    d = os.path.dirname(os.path.abspath(path))
    if make_dirs:
        os.makedirs(d, exist_ok=True)
    root, ext = os.path.splitext(os.path.basename(path))
    # keep the extension: savefig and friends choose the format by it
    fd, tmp = tempfile.mkstemp(dir=d, prefix="." + root + ".", suffix=".tmp" + ext)
    os.close(fd)
    try:
        writer(tmp)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)   # mkstemp makes it 0600
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def write_atomic(path, data, mode="w", make_dirs=False):
    """path gets data (str with mode "w", bytes with "wb") or nothing at all."""
    def put(tmp):
        with open(tmp, mode) as f:
            f.write(data)
    return write_with(path, put, make_dirs)
