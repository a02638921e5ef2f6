# results/ holds what sweeps write and the report tooling (Python + matplotlib); nothing to build.
