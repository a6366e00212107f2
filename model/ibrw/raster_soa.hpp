// The warp array's internal layout, shared by TileRasterizer (raster.hpp, raster.cpp) and its SIMD
// kernels (raster_simd-inl.h): the fields of the quad setup's records and of the queue of records
// to set up, each kept as structure of arrays (field f of record k at f * capacity + k), so that a
// kernel loads one field of a vector of records at once.
#pragma once

namespace we::ibrw::soa {

// A record's integer fields: (ox, oy), the integer location the channels are relative to, then
// channels x, y, r, g, b of start, dl, step and dstep (raster.hpp's records).
enum IntField {
  kOx,
  kOy,
  kNu,
  kNv,
  kStart,
  kDl = kStart + 5,
  kStep = kDl + 5,
  kDstep = kStep + 5,
  kIntFields = kDstep + 5
};
// A record's float fields: the corners' bounds relative to (ox, oy), and the z channel of start,
// dl, step, dstep.
enum FloatField { kXlo, kXhi, kYlo, kYhi, kStartZ, kDlZ, kStepZ, kDstepZ, kFloatFields };
// A queued record's corners (TileRasterizer::queue_record).
enum QueuedCode { kRight = 1, kDown = 2, kFirstRow = 4 };
// A queued record's fields: c00, the code, n_u, n_v.
enum QueuedField { kQ00, kQCode, kQNu, kQNv, kQueuedFields };

}  // namespace we::ibrw::soa
