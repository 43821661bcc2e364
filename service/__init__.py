"""formation-designer's REST service (FastAPI): validation and translation around ``designer``.

``uvicorn service.main:app`` serves it; ``service.main.create_app(settings)``
builds it.  This package's ``__init__`` stays import-light: the decoder
processes of :mod:`service.decoding` import ``service`` without the web stack.
"""
