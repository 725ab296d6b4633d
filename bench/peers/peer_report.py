"""The output step of the peer comparisons: the Markdown table on stdout and, with
--markdown FILE, appended to FILE, where run_peers.py and the docs collect the tables."""


def emit(lines, markdown=None):
    print("\n".join(lines))
    if markdown:
        with open(markdown, "a") as f:
            f.write("\n".join(lines) + "\n")
