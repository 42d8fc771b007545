"""The byte route between numpy and the packed fields (orient._wire) gives exactly what the
protobuf API gives, for every shape of message it may meet."""

import numpy as np
import pytest

from orient import _wire
from orient._proto import convert_pb2


@pytest.fixture
def rng():
    return np.random.default_rng(2026)


@pytest.mark.parametrize("shape", [(0, 4), (1, 4), (256, 4), (33, 9), (5, 3)])
def test_fill_batch_serializes_as_the_protobuf_api_does(rng, shape):
    samples = rng.normal(size=shape)
    samples[0:1] = [np.nan] * shape[1] if shape[0] else samples[0:1]  # NaN goes through as is
    ours = convert_pb2.SampleBatch()
    _wire.fill_batch(ours, samples, None)
    theirs = convert_pb2.SampleBatch()
    theirs.values.extend(samples.ravel().tolist())
    assert ours.SerializeToString() == theirs.SerializeToString()
    np.testing.assert_array_equal(np.array(ours.values), samples.ravel())


def test_fill_batch_takes_fortran_order_and_timestamps(rng):
    samples = np.asfortranarray(rng.normal(size=(7, 4)))
    timestamps = np.arange(7, dtype=np.int64) * 10**9
    batch = convert_pb2.SampleBatch()
    _wire.fill_batch(batch, samples, timestamps)
    np.testing.assert_array_equal(np.array(batch.values), samples.ravel(order="C"))
    assert list(batch.timestamps_ns) == timestamps.tolist()


def _result(values, gimbal, n):
    result = convert_pb2.BatchResult(sample_count=n, output_count=n)
    result.values.extend(values)
    result.gimbal_lock.extend(gimbal)
    result.errors.add(index=1, code=1, message="value 0 is NaN")
    return result


@pytest.mark.parametrize("n,m", [(0, 3), (1, 3), (256, 4), (100, 9)])
def test_result_arrays_match_the_protobuf_api(rng, n, m):
    values = rng.normal(size=n * m).tolist()
    gimbal = (rng.random(n) < 0.3).tolist() if m == 3 else []
    got_values, got_gimbal = _wire.result_arrays(_result(values, gimbal, n), m)
    assert got_values.shape == (n, m)
    np.testing.assert_array_equal(got_values.ravel(), np.array(values))
    expected_gimbal = np.array(gimbal, dtype=bool) if gimbal else np.zeros(n, dtype=bool)
    np.testing.assert_array_equal(got_gimbal, expected_gimbal)
    assert got_values.flags.writeable and got_gimbal.flags.writeable


def test_result_arrays_of_a_message_merged_from_pieces(rng):
    # Two serialized pieces concatenated hold the packed field in two chunks; the reader joins
    # them (or, once protobuf re-serializes the merged message, reads the one chunk).
    first, second = rng.normal(size=6).tolist(), rng.normal(size=6).tolist()
    piece_a = convert_pb2.BatchResult(sample_count=4, output_count=4)
    piece_a.values.extend(first)
    piece_b = convert_pb2.BatchResult()
    piece_b.values.extend(second)
    merged = convert_pb2.BatchResult()
    merged.MergeFromString(piece_a.SerializeToString() + piece_b.SerializeToString())
    values, gimbal = _wire.result_arrays(merged, 3)
    np.testing.assert_array_equal(values.ravel(), np.array(first + second))
    assert values.shape == (4, 3) and not gimbal.any()


def _stream_response(result):
    response = convert_pb2.ConvertStreamResponse(sequence=9, source_id="imu", result=result)
    response.summary.samples_in = 10
    return response


def _convert_response(result):
    response = convert_pb2.ConvertResponse(result=result)
    response.conversion.output_width = 3
    return response


# Convert's result is field 2, the stream's field 3: each view reads its own.
@pytest.mark.parametrize("make,parse", [(_stream_response, _wire.parse_stream_response),
                                        (_convert_response, _wire.parse_convert_response)])
def test_parsers_give_the_message_and_its_packed_fields(rng, make, parse):
    values = rng.normal(size=30).tolist()
    gimbal = [True, False] * 5
    response = make(_result(values, gimbal, 10))
    message, packed = parse(response.SerializeToString())
    assert message == response
    # The view itself holds the values (result_arrays would mask a wrong one by its slow route).
    assert np.frombuffer(packed.values, dtype="<f8").tolist() == values
    got_values, got_gimbal = _wire.result_arrays(message.result, 3, packed)
    np.testing.assert_array_equal(got_values.ravel(), np.array(values))
    np.testing.assert_array_equal(got_gimbal, np.array(gimbal))


def test_a_result_split_in_chunks_takes_the_slow_route(rng):
    # On the wire a packed field may come in pieces; the bytes view keeps only the last
    # piece, the counts differ, and the protobuf API (which joins them) answers instead.
    first, second = rng.normal(size=6).tolist(), rng.normal(size=3).tolist()
    piece_a = convert_pb2.ConvertStreamResponse(sequence=1)
    piece_a.result.sample_count = 3
    piece_a.result.output_count = 3
    piece_a.result.values.extend(first)
    piece_b = convert_pb2.ConvertStreamResponse()
    piece_b.result.values.extend(second)
    message, packed = _wire.parse_stream_response(
        piece_a.SerializeToString() + piece_b.SerializeToString()
    )
    assert len(packed.values) == 8 * 3  # the last piece only
    values, gimbal = _wire.result_arrays(message.result, 3, packed)
    np.testing.assert_array_equal(values.ravel(), np.array(first + second))
    assert values.shape == (3, 3) and not gimbal.any()
    assert values.flags.writeable
