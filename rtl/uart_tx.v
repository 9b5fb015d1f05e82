`default_nettype none
// uart_tx: 8N1 UART transmitter.
//
// A byte accepted on s_axis (valid && ready at a rising edge) goes out as a start bit (0),
// 8 data bits LSB first and a stop bit (1), each exactly CLKS_PER_BIT clocks, starting at
// that edge. s_axis_tready is high when idle and in the last clock of the stop bit, so a
// waiting next byte follows with no idle gap (one byte per 10 * CLKS_PER_BIT clocks).
// tx is a register output (idle high, high in reset).
//
// Latency: tx falls at the edge that accepts the byte. CLKS_PER_BIT >= 1.
// Ports: clk, rst (synchronous, active high)
//        s_axis_tvalid, s_axis_tready, s_axis_tdata[7:0]   byte stream in
//        tx                                                serial output
module uart_tx #(
    parameter CLKS_PER_BIT = 434
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       s_axis_tvalid,
    output wire       s_axis_tready,
    input  wire [7:0] s_axis_tdata,
    output reg        tx
);
    localparam CW = (CLKS_PER_BIT > 1) ? $clog2(CLKS_PER_BIT) : 1;
    localparam integer FULL_I = CLKS_PER_BIT - 1;
    localparam [CW-1:0] FULL_LAST = FULL_I[CW-1:0];

    reg          busy;
    reg [CW-1:0] cnt;
    reg [3:0]    bitn;     // bit on the line: 0 start, 1..8 data, 9 stop
    reg [8:0]    shreg;    // bits still to send, LSB next, stop bit on top

    wire bit_end = (cnt == FULL_LAST);
    assign s_axis_tready = !busy || (bit_end && bitn == 4'd9);

    always @(posedge clk) begin
        if (rst) begin
            busy  <= 1'b0;
            cnt   <= {CW{1'b0}};
            bitn  <= 4'd0;
            shreg <= 9'h1FF;
            tx    <= 1'b1;
        end else if (s_axis_tvalid && s_axis_tready) begin
            busy  <= 1'b1;
            cnt   <= {CW{1'b0}};
            bitn  <= 4'd0;
            shreg <= {1'b1, s_axis_tdata};
            tx    <= 1'b0;
        end else if (busy) begin
            if (bit_end) begin
                cnt <= {CW{1'b0}};
                if (bitn == 4'd9) begin
                    busy <= 1'b0;
                end else begin
                    bitn  <= bitn + 1'b1;
                    tx    <= shreg[0];
                    shreg <= {1'b1, shreg[8:1]};
                end
            end else begin
                cnt <= cnt + 1'b1;
            end
        end
    end
endmodule
`default_nettype wire
