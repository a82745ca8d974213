"""When the campaign's drones may fly (docs/model.md section 10): the flying windows in hours
since ``campaign.start``, and local clock times.

A window is a (start_h, end_h) pair of hours since the campaign's start, inside [0, hours]; a
sortie takes off and lands inside one. ``campaign.windows`` gives them as ``daylight`` (civil
dawn to civil dusk, the sun 6 degrees below the horizon, at the centre of the region on each
local day, computed with astral), as daily local windows ``[[HH:MM, HH:MM], ...]``, or as
``None`` (round the clock: one window, the whole horizon).
"""

from __future__ import annotations

import datetime as dt
import functools
from collections.abc import Sequence
from dataclasses import dataclass
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from dronego.errors import ConfigError

#: A flying window: hours since the campaign's start (start, end).
Window = tuple[float, float]


def bbox_centre(bbox: Sequence[float]) -> tuple[float, float]:
    """(longitude, latitude) in degrees of the centre of ``bbox`` (west, south, east, north)."""
    west, south, east, north = (float(v) for v in bbox)
    return (west + east) / 2.0, (south + north) / 2.0


@functools.lru_cache(maxsize=16)
def _zone_at(lon: float, lat: float) -> str | None:
    """The IANA zone name at (``lon``, ``lat``) degrees by timezonefinder, or None at sea far
    from any zone; looked up once per place (loading its data takes a tenth of a second)."""
    from timezonefinder import TimezoneFinder

    return TimezoneFinder().timezone_at(lng=lon, lat=lat)


def resolve_timezone(timezone: str, bbox: Sequence[float] | None) -> ZoneInfo:
    """The IANA zone ``timezone``, or with ``auto`` the zone at the centre of ``bbox`` (found
    with timezonefinder). A ConfigError names ``campaign.timezone`` when it is unknown."""
    name = str(timezone)
    if name == "auto":
        if bbox is None:
            raise ConfigError("config key campaign.timezone: auto needs region.bbox")
        lon, lat = bbox_centre(bbox)
        found = _zone_at(lon, lat)
        if found is None:
            raise ConfigError(
                f"config key campaign.timezone: auto found no time zone at {lat:.3f} N, "
                f"{lon:.3f} E (the centre of region.bbox); name one"
            )
        name = found
    try:
        return ZoneInfo(name)
    except (ZoneInfoNotFoundError, ValueError) as error:
        raise ConfigError(f"config key campaign.timezone: unknown time zone {name!r}") from error


def parse_start(start: str, zone: ZoneInfo) -> dt.datetime:
    """``campaign.start`` (local ISO 8601 date and time, e.g. 2017-09-21T06:00) as an aware
    datetime in ``zone``; one with an offset is converted to ``zone``."""
    try:
        moment = dt.datetime.fromisoformat(str(start))
    except ValueError as error:
        raise ConfigError(
            f"config key campaign.start: {start!r} is not an ISO 8601 date and time "
            "(e.g. 2017-09-21T06:00)"
        ) from error
    if moment.tzinfo is None:
        return moment.replace(tzinfo=zone)
    return moment.astimezone(zone)


@dataclass(frozen=True)
class Clock:
    """Local clock times of hours since ``start`` (an aware datetime, in the campaign's
    zone)."""

    start: dt.datetime

    def at(self, hours: float) -> dt.datetime:
        """The local date and time ``hours`` after the start (through UTC, so that a change of
        offset is counted right)."""
        utc = self.start.astimezone(dt.UTC) + dt.timedelta(hours=float(hours))
        return utc.astimezone(self.start.tzinfo)

    def iso(self, hours: float) -> str:
        """:meth:`at` as ISO 8601 with its offset, to the second (empty for NaN hours)."""
        if hours != hours:
            return ""
        return self.at(hours).isoformat(timespec="seconds")

    def hours(self, moment: dt.datetime) -> float:
        """Hours from the start to the aware ``moment`` (through UTC: aware datetimes of one
        zone subtract as wall clock times)."""
        elapsed = moment.astimezone(dt.UTC) - self.start.astimezone(dt.UTC)
        return elapsed.total_seconds() / 3600.0


def _clock_time(text: str) -> dt.time:
    try:
        return dt.time.fromisoformat(str(text))
    except ValueError as error:
        raise ConfigError(
            f"config key campaign.windows: {text!r} is not a local time HH:MM"
        ) from error


def _days(clock: Clock, hours: float) -> list[dt.date]:
    """The local days the horizon touches, with one either side."""
    first, last = clock.at(0).date(), clock.at(hours).date()
    return [first + dt.timedelta(days=i) for i in range(-1, (last - first).days + 2)]


def _daylight(clock: Clock, hours: float, lon: float, lat: float) -> list[Window]:
    """Civil dawn to civil dusk of every local day the horizon touches (astral)."""
    from astral import Observer
    from astral.sun import dawn, dusk, elevation

    observer = Observer(latitude=lat, longitude=lon)
    zone = clock.start.tzinfo
    spans = []
    for day in _days(clock, hours):
        try:
            begin = dawn(observer, day, tzinfo=zone)
            end = dusk(observer, day, tzinfo=zone)
        except ValueError:  # the sun never crosses -6 degrees that day
            noon = dt.datetime.combine(day, dt.time(12), tzinfo=zone)
            if elevation(observer, noon) <= -6.0:
                continue
            begin = dt.datetime.combine(day, dt.time(0), tzinfo=zone)
            end = begin + dt.timedelta(days=1)
        if end < begin:  # dusk after local midnight: the next day's
            end = dusk(observer, day + dt.timedelta(days=1), tzinfo=zone)
        spans.append((clock.hours(begin), clock.hours(end)))
    return spans


def _daily(clock: Clock, hours: float, windows: Sequence[Sequence[str]]) -> list[Window]:
    """The daily local ``windows`` ([HH:MM, HH:MM], start before end) of every day."""
    times = []
    for i, window in enumerate(windows):
        if len(window) != 2:
            raise ConfigError(f"config key campaign.windows[{i}]: {window!r} is not [start, end]")
        begin, end = _clock_time(window[0]), _clock_time(window[1])
        if not begin < end:
            raise ConfigError(
                f"config key campaign.windows[{i}]: start {window[0]} is not before end {window[1]}"
            )
        times.append((begin, end))
    zone = clock.start.tzinfo
    spans = []
    for day in _days(clock, hours):
        for begin, end in times:
            spans.append(
                (
                    clock.hours(dt.datetime.combine(day, begin, tzinfo=zone)),
                    clock.hours(dt.datetime.combine(day, end, tzinfo=zone)),
                )
            )
    return spans


def flying_windows(
    clock: Clock,
    hours: float,
    windows: str | Sequence[Sequence[str]] | None,
    bbox: Sequence[float] | None = None,
) -> tuple[Window, ...]:
    """The flying windows of ``campaign.windows`` within the horizon of ``hours`` from the
    clock's start, in time order, clipped to [0, hours], overlapping ones merged, empty ones
    dropped. ``daylight`` needs ``bbox`` (region.bbox: west, south, east, north)."""
    if windows is None:
        spans = [(0.0, float(hours))]
    elif isinstance(windows, str):
        if windows != "daylight":
            raise ConfigError(
                f"config key campaign.windows: {windows!r} is not daylight, a list of "
                "[HH:MM, HH:MM] or null"
            )
        if bbox is None:
            raise ConfigError("config key campaign.windows: daylight needs region.bbox")
        spans = _daylight(clock, hours, *bbox_centre(bbox))
    else:
        spans = _daily(clock, hours, windows)
    merged: list[list[float]] = []
    for begin, end in sorted((max(0.0, b), min(float(hours), e)) for b, e in spans):
        if end <= begin:
            continue
        if merged and begin <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], end)
        else:
            merged.append([begin, end])
    return tuple((b, e) for b, e in merged)
