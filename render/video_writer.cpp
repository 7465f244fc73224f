#include "render/video_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}
#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/base/output_file.hpp"
#include "render/gl_context.hpp"

namespace wire::render {
namespace {
constexpr size_t kQueueFrames = 4;

std::string av_message(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof buf);
  return buf;
}
}  // namespace

struct VideoWriter::Impl {
  std::string path, tmp;
  VideoOptions opt;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  std::string encoder_name;
  bool header_written = false, finished = false;
  int64_t next_pts = 0;
  int queued = 0;

  // The encoding thread and its queue.
  std::thread worker;
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::vector<uint8_t>> queue, spare;
  bool closing = false;
  std::string error;  // the worker's first failure

  ~Impl() {
    stop_worker();
    if (enc) avcodec_free_context(&enc);
    if (frame) av_frame_free(&frame);
    if (packet) av_packet_free(&packet);
    if (sws) sws_freeContext(sws);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!finished && !tmp.empty()) ::unlink(tmp.c_str());
  }

  void stop_worker() {
    {
      std::lock_guard<std::mutex> lock(mu);
      closing = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }

  void open() {
    if (opt.width % 2 || opt.height % 2 || opt.width < 16 || opt.height < 16)
      throw RenderError("video size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                        " must be even and at least 16x16");
    if (opt.fps < 1 || opt.fps > 240) throw RenderError("video fps must be 1 to 240");
    // x264 prints its statistics at info level; only errors reach the user.
    av_log_set_level(AV_LOG_ERROR);
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (!codec) throw RenderError("this FFmpeg has no H.264 encoder (install libavcodec59 with libx264)");
    encoder_name = codec->name;

    const std::filesystem::path p(path);
    tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
    if (avformat_alloc_output_context2(&fmt, nullptr, "mp4", tmp.c_str()) < 0 || !fmt)
      throw RenderError("cannot set up an MP4 container");
    enc = avcodec_alloc_context3(codec);
    enc->width = opt.width;
    enc->height = opt.height;
    enc->time_base = AVRational{1, opt.fps};
    enc->framerate = AVRational{opt.fps, 1};
    enc->pix_fmt = AV_PIX_FMT_YUV420P;
    enc->gop_size = 2 * opt.fps;
    enc->thread_count = opt.threads;
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (encoder_name == "libx264") {
      av_opt_set(enc->priv_data, "preset", opt.preset.c_str(), 0);
      av_opt_set(enc->priv_data, "crf", std::to_string(opt.crf).c_str(), 0);
    }
    if (int e = avcodec_open2(enc, codec, nullptr); e < 0) throw RenderError("cannot open " + encoder_name + ": " + av_message(e));
    stream = avformat_new_stream(fmt, nullptr);
    stream->time_base = enc->time_base;
    avcodec_parameters_from_context(stream->codecpar, enc);
    if (int e = avio_open(&fmt->pb, tmp.c_str(), AVIO_FLAG_WRITE); e < 0)
      throw engine::OutputError("cannot write " + path + ": " + av_message(e));
    if (int e = avformat_write_header(fmt, nullptr); e < 0)
      throw engine::OutputError("cannot write " + path + ": " + av_message(e));
    header_written = true;

    frame = av_frame_alloc();
    frame->format = enc->pix_fmt;
    frame->width = opt.width;
    frame->height = opt.height;
    if (av_frame_get_buffer(frame, 0) < 0) throw RenderError("out of memory for a video frame");
    packet = av_packet_alloc();
    sws = sws_getContext(opt.width, opt.height, AV_PIX_FMT_RGBA, opt.width, opt.height, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                         nullptr, nullptr, nullptr);
    if (!sws) throw RenderError("cannot set up the RGBA to YUV conversion");
    worker = std::thread([this] { run(); });
  }

  // Sends a frame (or the flush, for nullptr) and writes what comes out.
  void encode(AVFrame* f) {
    if (int e = avcodec_send_frame(enc, f); e < 0) throw RenderError("encoding failed: " + av_message(e));
    for (;;) {
      const int e = avcodec_receive_packet(enc, packet);
      if (e == AVERROR(EAGAIN) || e == AVERROR_EOF) return;
      if (e < 0) throw RenderError("encoding failed: " + av_message(e));
      // Every frame lasts one tick; without it the muxer gives the last frame
      // no duration and players (and ffprobe) drop it.
      if (packet->duration <= 0) packet->duration = 1;
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      if (int w = av_interleaved_write_frame(fmt, packet); w < 0)
        throw engine::OutputError("cannot write " + path + ": " + av_message(w));
    }
  }

  void run() {
    for (;;) {
      std::vector<uint8_t> rgba;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [this] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        rgba = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      try {
        if (av_frame_make_writable(frame) < 0) throw RenderError("out of memory for a video frame");
        const uint8_t* src[1] = {rgba.data()};
        const int stride[1] = {opt.width * 4};
        sws_scale(sws, src, stride, 0, opt.height, frame->data, frame->linesize);
        frame->pts = next_pts++;
        encode(frame);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (error.empty()) error = e.what();
      }
      std::lock_guard<std::mutex> lock(mu);
      spare.push_back(std::move(rgba));
    }
  }

  void rethrow() {
    std::lock_guard<std::mutex> lock(mu);
    if (!error.empty()) throw RenderError(path + ": " + error);
  }
};

VideoWriter::VideoWriter(const std::string& path, const VideoOptions& opt) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->opt = opt;
  impl_->open();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add_frame(const uint8_t* rgba) {
  Impl& m = *impl_;
  m.rethrow();
  const size_t bytes = static_cast<size_t>(m.opt.width) * m.opt.height * 4;
  std::vector<uint8_t> buf;
  {
    std::unique_lock<std::mutex> lock(m.mu);
    m.cv.wait(lock, [&] { return m.queue.size() < kQueueFrames; });
    if (!m.spare.empty()) {
      buf = std::move(m.spare.back());
      m.spare.pop_back();
    }
  }
  buf.assign(rgba, rgba + bytes);
  {
    std::lock_guard<std::mutex> lock(m.mu);
    m.queue.push_back(std::move(buf));
    ++m.queued;
  }
  m.cv.notify_all();
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.stop_worker();
  m.rethrow();
  m.encode(nullptr);
  if (int e = av_write_trailer(m.fmt); e < 0) throw engine::OutputError("cannot write " + m.path + ": " + av_message(e));
  if (int e = avio_closep(&m.fmt->pb); e < 0) throw engine::OutputError("cannot write " + m.path + ": " + av_message(e));
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) throw engine::OutputError("cannot write " + m.path + ": " + ec.message());
  m.finished = true;
}

int VideoWriter::frames() const { return impl_->queued; }
std::string VideoWriter::encoder() const { return impl_->encoder_name; }

}  // namespace wire::render
