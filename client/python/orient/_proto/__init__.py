"""Generated orient.v1 stubs (private).

The modules beside this file (``spec_pb2``, ``convert_pb2``, ``describe_pb2``,
``orient_service_pb2``, ``orient_service_pb2_grpc``) are generated from ``proto/orient/v1`` by
the build and are not in the source tree; ``health.desc`` holds the grpc.health.v1 descriptors.
Use the public API in :mod:`orient` instead of importing these directly.
"""
