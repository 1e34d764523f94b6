"""Files written whole or not at all, for the scripts beside alm (figures, reports, tables).

Each writes into a temporary file beside the target (created exclusively), flushes it to disk and
renames it over the target, as alm's own files are written: an interrupted plot or report never
leaves half an image or half a page under the final name."""

import os
import tempfile


def _replace(path, write, binary):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp.", dir=directory)
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8", "newline": ""})) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path, text):
    """Writes text to path (UTF-8), atomically."""
    _replace(path, lambda f: f.write(text), binary=False)


def copy_file(src, dst):
    """Copies src to dst, atomically."""
    with open(src, "rb") as f:
        data = f.read()
    _replace(dst, lambda f: f.write(data), binary=True)


def save_figure(fig, path, **kwargs):
    """fig.savefig(path, **kwargs), atomically; the format is the path's extension."""
    fmt = os.path.splitext(path)[1].lstrip(".") or "png"
    _replace(path, lambda f: fig.savefig(f, format=fmt, **kwargs), binary=True)
