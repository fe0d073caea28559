"""Game events: the named happenings of a step (hop, score, bump, game_over ...), queued for whoever listens.

Systems and rules raise events; the sound mixer, a HUD or statistics read
them. One call raises many events of one name at once (bulk first)::

    from popecs import events
    events.emit(world, "bump", count=len(hits), positions=cols.pos[rows])   # every bump of the step
    events.emit(world, "whoosh")                                            # a rule's own event

A world has an event queue only once something wants events
(:func:`events_plugin`, which a configured game adds when its
configuration has ``[sounds]`` or ``[events]``); before that
:func:`emit` costs one dictionary look-up and keeps nothing, so a game
without listeners pays nothing. The queue lives beside the world, never in
its resources: events are not simulation state, so saves, replays and the
state digest are the same with and without them.

Each step's events are handed, at the end of the step (an
:class:`EventSystem` that runs after everything else), to the
subscribers (``queue.subscribe(fn)``: ``fn(batches)``, every step, with
an empty list when nothing happened), then the queue is emptied. Within
the step, ``queue.pending()`` shows what was raised so far (for rules
that run later in the step).
"""
from popecs.events.queue import (GAME_EVENTS, EventBatch, EventQueue, EventSystem, Subscriber, emit, events_plugin,
                                 queue_of)

__all__ = ["EventBatch", "EventQueue", "EventSystem", "GAME_EVENTS", "Subscriber", "emit", "events_plugin",
           "queue_of"]
