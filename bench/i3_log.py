"""Read and write the BMW i3 trip logs as the car wrote them: ';' separated, a Latin-1 header
(degree signs), empty cells where a channel has no sample. Shared by the bench/i3_*.py scripts."""
import os


def read_log(path):
    """(header, rows): the header's column names and every data row as a list of cell strings."""
    with open(path, encoding="latin-1", newline="") as f:
        lines = f.read().splitlines()
    return lines[0].split(";"), [line.split(";") for line in lines[1:] if line]


def column(header, prefix):
    """The index of the first column whose name starts with `prefix` ("Battery Current")."""
    for k, name in enumerate(header):
        if name.startswith(prefix):
            return k
    raise SystemExit(f"no column starting with '{prefix}' in the log's header")


def write_log(path, header, rows):
    """Writes through a temporary file renamed into place, so a failed run leaves no half log."""
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="latin-1", newline="") as f:
        f.write(";".join(header) + "\n")
        for r in rows:
            f.write(";".join(r) + "\n")
    os.replace(tmp, path)
