// cordic: iterative CORDIC (one micro-rotation per clock), rotation and vectoring over the
// full circle.
//
// Function (s_axis_mode selects)
//   0 = rotate: (x, y) rotated counter-clockwise by the angle z:
//       m_axis_x + j m_axis_y ~ K (x + j y) e^(j 2 pi z / 2^32), m_axis_z ~ 0 (residual angle).
//   1 = vector: m_axis_z ~ atan2(y, x) as an unsigned turn fraction in [0, 2^32),
//       m_axis_x ~ K sqrt(x^2 + y^2), m_axis_y ~ 0.
//   K = prod_{i<ITER} sqrt(1 + 2^-2i) ~ 1.6468 (ITER >= 10) is NOT compensated on chip.
//   atan2(0, 0) is not defined: the vector (0, 0) returns x = y = 0 and some angle.
//
// Algorithm (exactly what nsfpga.model.cordic computes)
//   Quadrant pre-rotation (exact):
//     rotate: if 2^30 < z < 3 * 2^30 (90 < z < 270 deg): x = -x, y = -y, z = z + 2^31 (mod 2^32);
//             afterwards z, read as signed, lies in [-2^30, 2^30] (|z| <= 90 deg).
//     vector: if x < 0: x = -x, y = -y, z = 2^31 (180 deg); else z = 0. Now x >= 0.
//   Micro-rotation i = 0 .. ITER-1 (>>> is the arithmetic right shift, i.e. floor):
//     d  = +1 if (rotate: z as signed >= 0; vector: y < 0), else d = -1
//     x' = x - d (y >>> i),   y' = y + d (x >>> i),   z' = z - d atan_i  (mod 2^32)
//   d = +1 turns the vector counter-clockwise by atan(2^-i). In rotation mode z is the angle
//   still to be turned, so it is decreased by what was turned (z -> 0). In vectoring mode
//   d = +1 for y < 0 turns the vector towards the +x axis (y -> 0); the vector turned by
//   sum d_i atan_i to reach angle 0, so its angle was -sum d_i atan_i, which is what
//   z' = z - d atan_i accumulates (plus the 180 deg of the pre-rotation when x was negative).
//   atan_i = round(atan(2^-i) / (2 pi) * 2^32), the constant table below (0 for i >= 31).
//   The sum of the table is ~99.9 deg > 90 deg, so both modes converge over the half plane
//   left by the pre-rotation.
//
// Number formats
//   x, y: s(W) two's complement. The inputs must fit in W-2 bits (|x|, |y| < 2^(W-3)):
//   |(x, y)| <= sqrt(2) 2^(W-3), every intermediate is at most K sqrt(2) |(x, y)| plus a few
//   LSB (< 2.33 * 2^(W-3) < 2^(W-1)), so nothing overflows and the negations are exact.
//   z: u32 turn fraction (2^32 = 360 deg), read as signed for the sign test.
//
// Timing
//   s_axis_tready is high only when the core is idle (nothing in flight and the previous
//   result taken). The input is registered at the accepting edge t; edge t + 1 does the
//   pre-rotation; edges t + 2 .. t + ITER + 1 the micro-rotations. m_axis_tvalid is high from
//   edge t + ITER + 1 and holds (with m_axis_x/y/z stable) until m_axis_tready; the result
//   can be taken at edge t + ITER + 2 at the earliest: latency ITER + 2 clocks. The core is
//   idle again the clock after the result is taken: one operation every ITER + 3 clocks.
//
// Parameters
//   W     width of x and y (signed)
//   ITER  number of micro-rotations, 1 .. 64
//
// Ports
//   clk, rst                    clock, synchronous active-high reset (to idle, no result)
//   s_axis_tvalid/tready        input handshake
//   s_axis_mode                 0 = rotate, 1 = vector
//   s_axis_x/y[W-1:0]           signed input vector (within W-2 bits)
//   s_axis_z[31:0]              rotation angle (u32 turn fraction; ignored when vectoring)
//   m_axis_tvalid/tready        output handshake
//   m_axis_x/y[W-1:0]           signed result vector
//   m_axis_z[31:0]              residual angle (rotate) or atan2(y, x) (vector)
`default_nettype none

module cordic #(
    parameter W    = 78,
    parameter ITER = 30
) (
    input  wire                clk,
    input  wire                rst,
    input  wire                s_axis_tvalid,
    output wire                s_axis_tready,
    input  wire                s_axis_mode,
    input  wire signed [W-1:0] s_axis_x,
    input  wire signed [W-1:0] s_axis_y,
    input  wire        [31:0]  s_axis_z,
    output wire                m_axis_tvalid,
    input  wire                m_axis_tready,
    output wire signed [W-1:0] m_axis_x,
    output wire signed [W-1:0] m_axis_y,
    output wire        [31:0]  m_axis_z
);

    localparam integer IW = $clog2(ITER + 1);
    localparam integer LAST_I = ITER - 1;
    localparam [IW-1:0] LAST = LAST_I[IW-1:0];

    localparam [1:0] S_IDLE = 2'd0;
    localparam [1:0] S_PRE  = 2'd1;
    localparam [1:0] S_ROT  = 2'd2;
    localparam [1:0] S_DONE = 2'd3;

    localparam [31:0] Z_90  = 32'h4000_0000;
    localparam [31:0] Z_180 = 32'h8000_0000;
    localparam [31:0] Z_270 = 32'hC000_0000;

    // round(atan(2^-i) / (2 pi) * 2^32); generated once with Python's math.atan.
    function [31:0] atan_lut;
        input [7:0] i;
        begin
            case (i)
                8'd0:    atan_lut = 32'd536870912;
                8'd1:    atan_lut = 32'd316933406;
                8'd2:    atan_lut = 32'd167458907;
                8'd3:    atan_lut = 32'd85004756;
                8'd4:    atan_lut = 32'd42667331;
                8'd5:    atan_lut = 32'd21354465;
                8'd6:    atan_lut = 32'd10679838;
                8'd7:    atan_lut = 32'd5340245;
                8'd8:    atan_lut = 32'd2670163;
                8'd9:    atan_lut = 32'd1335087;
                8'd10:   atan_lut = 32'd667544;
                8'd11:   atan_lut = 32'd333772;
                8'd12:   atan_lut = 32'd166886;
                8'd13:   atan_lut = 32'd83443;
                8'd14:   atan_lut = 32'd41722;
                8'd15:   atan_lut = 32'd20861;
                8'd16:   atan_lut = 32'd10430;
                8'd17:   atan_lut = 32'd5215;
                8'd18:   atan_lut = 32'd2608;
                8'd19:   atan_lut = 32'd1304;
                8'd20:   atan_lut = 32'd652;
                8'd21:   atan_lut = 32'd326;
                8'd22:   atan_lut = 32'd163;
                8'd23:   atan_lut = 32'd81;
                8'd24:   atan_lut = 32'd41;
                8'd25:   atan_lut = 32'd20;
                8'd26:   atan_lut = 32'd10;
                8'd27:   atan_lut = 32'd5;
                8'd28:   atan_lut = 32'd3;
                8'd29:   atan_lut = 32'd1;
                8'd30:   atan_lut = 32'd1;
                default: atan_lut = 32'd0;
            endcase
        end
    endfunction

    reg        [1:0]    state;
    reg        [IW-1:0] it;
    reg                 mode;
    reg signed [W-1:0]  x;
    reg signed [W-1:0]  y;
    reg        [31:0]   z;

    wire [7:0]  it8  = {{(8 - IW){1'b0}}, it};
    wire [31:0] atan = atan_lut(it8);

    wire signed [W-1:0] xs = x >>> it;
    wire signed [W-1:0] ys = y >>> it;
    wire                d  = mode ? y[W-1] : ~z[31];

    wire flip_rot = (z > Z_90) && (z < Z_270);
    wire flip_vec = x[W-1];
    wire flip     = mode ? flip_vec : flip_rot;

    wire [31:0] z_pre = mode ? (flip_vec ? Z_180 : 32'd0) : (flip_rot ? z + Z_180 : z);

    assign s_axis_tready = (state == S_IDLE);
    assign m_axis_tvalid = (state == S_DONE);
    assign m_axis_x      = x;
    assign m_axis_y      = y;
    assign m_axis_z      = z;

    always @(posedge clk) begin
        if (rst) begin
            state <= S_IDLE;
        end else begin
            case (state)
                S_IDLE: if (s_axis_tvalid) state <= S_PRE;
                S_PRE:  state <= S_ROT;
                S_ROT:  if (it == LAST) state <= S_DONE;
                S_DONE: if (m_axis_tready) state <= S_IDLE;
                default: state <= S_IDLE;
            endcase
        end
    end

    always @(posedge clk) begin
        case (state)
            S_IDLE: begin
                if (s_axis_tvalid) begin
                    mode <= s_axis_mode;
                    x    <= s_axis_x;
                    y    <= s_axis_y;
                    z    <= s_axis_z;
                end
            end
            S_PRE: begin
                it <= {IW{1'b0}};
                if (flip) begin
                    x <= -x;
                    y <= -y;
                end
                z <= z_pre;
            end
            S_ROT: begin
                it <= it + 1'b1;
                if (d) begin
                    x <= x - ys;
                    y <= y + xs;
                    z <= z - atan;
                end else begin
                    x <= x + ys;
                    y <= y - xs;
                    z <= z + atan;
                end
            end
            default: ;
        endcase
    end

endmodule

`default_nettype wire
