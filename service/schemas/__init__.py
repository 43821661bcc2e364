"""Request and response models, one module per resource (see ``common`` for the wire forms)."""
