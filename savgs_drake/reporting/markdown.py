"""Markdown pieces the reports share: table rows whose cells keep their columns, and the targets
(:class:`savgs_drake.studies.results.Check`) with the reason beside each miss."""


def cell(value) -> str:
    """``value`` as one table cell: a ``|`` in it escaped (``\\|``) so the row does not split,
    line breaks joined into spaces."""
    return " ".join(str(value).splitlines()).replace("|", "\\|")


def row(*cells) -> str:
    """One table row, every cell through :func:`cell`."""
    return "| " + " | ".join(cell(c) for c in cells) + " |"


def table(header, rows) -> list:
    """A table's lines: the ``header`` row, the rule and one line per row of ``rows``."""
    return [row(*header), "|" + "---|" * len(header), *(row(*r) for r in rows)]


def why(check) -> str:
    """A check's reason column: blank when met, its reason when missed, or a plain statement that
    no reason is recorded (a miss to look into)."""
    if check.met:
        return ""
    return check.reason or "no recorded reason: unexplained"


def checks_table(checks) -> list:
    """The targets as a table: target, measured, met, and why a miss is missed."""
    return table(("target", "measured", "met", "why not"),
                 [(c.name, c.measured, "yes" if c.met else "NO", why(c)) for c in checks])


def checks_list(checks) -> list:
    """The targets as a checklist, the reason after each miss."""
    return [f"- [{'x' if c.met else ' '}] {c.name}: {c.measured}"
            + ("" if c.met else f" (missed: {why(c)})") for c in checks]
