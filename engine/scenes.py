"""A scene: the one type that names what is planned, trained, tapped, simulated and catalogued.

An experiment scene (Table 5.1, Appendix E) is an object in an orientation on a support and a
receiver; a training scene (Appendix A) has an approach direction instead of a receiver; a
tap (Figure 4-7) has neither. The trial catalogue keys a scene by its object, orientation,
support and *factor*: the receiver or the approach.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The approach directions of strategy steps 1 and 5 (kb/strategies/vocabulary.lp): a training
#: scene has one of the first instead of a receiver.
OBJECT_APPROACHES = ("front", "side", "any")
RECEIVER_APPROACHES = ("front", "any")


@dataclass(frozen=True)
class Scene:
    """What a query, a plan, a simulation or a trial is about."""

    object: str
    orientation: str
    support: str
    receiver: str | None = None
    approach: str | None = None
    manipulator: str = "nexi"
    human_attentive: bool = True

    @classmethod
    def keyed(cls, obj: str, orientation: str, support: str, factor: str, training: bool) -> "Scene":
        """The scene of a catalogue key: ``factor`` is the approach of a training scene, else
        the receiver."""
        if training:
            return cls(obj, orientation, support, approach=factor)
        return cls(obj, orientation, support, receiver=factor)

    @property
    def factor(self) -> str | None:
        """The receiver of an experiment scene, the approach of a training scene."""
        return self.receiver if self.receiver is not None else self.approach

    @property
    def training(self) -> bool:
        """A training scene (Appendix A): an approach direction and no receiver."""
        return self.receiver is None and self.approach is not None

    def catalogued(self) -> "Scene":
        """The scene as the trial catalogue keeps it: its configuration and factor (the
        manipulator and the human's attention are not part of the key)."""
        return Scene.keyed(*self.where(), training=self.training)

    def where(self) -> tuple[str, str, str, str | None]:
        """Object, orientation, support and factor: how the trial catalogue keys a scene."""
        return self.object, self.orientation, self.support, self.factor

    def scope(self) -> dict[str, str]:
        """The scene as the reasoner's scope: a scene to plan (with its receiver, manipulator and
        the human's attention), a training scene (with its approach) or a configuration."""
        scope = {"object": self.object, "orientation": self.orientation, "support": self.support}
        if self.receiver is not None:
            scope.update(receiver=self.receiver, manipulator=self.manipulator,
                         human_attentive="yes" if self.human_attentive else "no")
        elif self.approach is not None:
            scope["approach"] = self.approach
        return scope
