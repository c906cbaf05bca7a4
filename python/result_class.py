# The class of every isu result in Python: the command's JSON as a dict (NumPy arrays for arrays of
# numbers), shown short. Executed by the module at import (python/isu_module.cc embeds this file);
# kept as Python source so that it reads as Python.


class Result(dict):
    """An isu result: a dict holding the command's JSON (docs/python.md), with NumPy arrays.

    repr() is a summary of a few lines (the whole dict is print(dict(r))); in a notebook it shows
    as a small table; to_frame() gives the result's rows as a pandas DataFrame where pandas is
    installed.
    """

    _MAX_LINES = 12

    def _describe(self, value):
        shape = getattr(value, "shape", None)
        if shape is not None:
            return "array %s" % (tuple(shape),)
        if isinstance(value, dict):
            return "dict of %d" % len(value)
        if isinstance(value, list):
            return "list of %d" % len(value)
        text = repr(value)
        return text if len(text) <= 60 else text[:57] + "..."

    def _rows(self):
        """(key, description) for the top-level keys, the schema first."""
        keys = sorted(self.keys(), key=lambda k: (k != "schema", k))
        return [(k, self._describe(self[k])) for k in keys]

    def __repr__(self):
        rows = self._rows()
        lines = ["isu.Result(%s" % self.get("schema", "?")]
        for k, d in rows[: self._MAX_LINES]:
            if k != "schema":
                lines.append("  %s: %s" % (k, d))
        if len(rows) > self._MAX_LINES:
            lines.append("  ... %d more keys" % (len(rows) - self._MAX_LINES))
        return "\n".join(lines) + ")"

    def _repr_html_(self):
        import html
        cells = "".join("<tr><td><code>%s</code></td><td>%s</td></tr>" % (html.escape(str(k)), html.escape(d))
                        for k, d in self._rows()[: self._MAX_LINES])
        return "<table><caption>isu result %s</caption>%s</table>" % (html.escape(str(self.get("schema", ""))), cells)

    def to_frame(self):
        """The result's rows as a pandas DataFrame: one row per budget result (orientation, method,
        one-sigma and worst-case cone angles in arcsec), per calibration coefficient, per caltime
        curve and data time, per simulation result."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("isu.Result.to_frame needs pandas (Debian: python3-pandas; pip: pandas)") from e
        schema = self.get("schema", "")
        if schema == "isu.budget/1":
            rows = []
            for r in self["results"]:
                row = {"orientation": r["orientation"], "method": r["method"], "latitude_deg": r["latitude_deg"]}
                for kind in ("one_sigma", "worst_case"):
                    for axis, v in r[kind]["cone_angles_arcsec"].items():
                        row["%s_%s_arcsec" % (kind, axis)] = v
                    row["%s_azimuth_arcsec" % kind] = r[kind]["azimuth_arcsec"]
                rows.append(row)
            return pandas.DataFrame(rows)
        if schema == "isu.calibration/1":
            return pandas.DataFrame(self["parameters"]).set_index("name")
        if schema == "isu.caltime/1":
            rows = []
            for c in self["curves"]:
                for i, dt in enumerate(c["dt_s"]):
                    row = {"sensor": c["sensor"], "axis": c["axis"], "bubble": c["bubble"], "kernel": c["kernel"], "dt_s": float(dt)}
                    for part in ("noise", "quantization"):
                        for k, v in c[part].items():
                            if getattr(v, "ndim", 0) == 1 and len(v) == len(c["dt_s"]):
                                row["%s_%s" % (part, k)] = float(v[i])
                    rows.append(row)
            return pandas.DataFrame(rows)
        for key in ("results", "curves", "parameters", "channels", "records"):
            if isinstance(self.get(key), list) and all(isinstance(x, dict) for x in self[key]):
                return pandas.json_normalize([{k: v for k, v in x.items() if getattr(v, "ndim", 0) == 0} for x in self[key]])
        raise ValueError("to_frame: this result (%s) has no list of rows; allowed: budget, calibration, caltime, simulation, "
                         "allan and verify results" % schema)
